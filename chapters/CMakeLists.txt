# One program per chapter: chapters/NN_name/main.cpp becomes target chNN_name in <build>/bin/.
# A chapter may add more sources of its own; it links only ris_common (chapters never include each other).
# With RIS_LTO (Release, GCC) each is linked with link-time optimisation over the core.
file(GLOB RIS_CHAPTER_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*)
foreach(dir ${RIS_CHAPTER_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/main.cpp)
    get_filename_component(name ${dir} NAME)
    set(target ch${name})
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    add_executable(${target} ${sources})
    target_link_libraries(${target} PRIVATE ris_common)
    if(RIS_LTO_ON)
      target_compile_options(${target} PRIVATE -flto=auto)
      target_link_options(${target} PRIVATE -flto=auto)
    endif()
  endif()
endforeach()
