// The one symbol every build of ris_common has, so the library is never empty.
namespace ris {
const char* version() { return "ris 0.1"; }
}  // namespace ris
