#version 3.7;
#declare A = 1/0;
sphere { <0,0,0>, sqrt(-1) }
difference { box { 0, 1 } }
/* unterminated
