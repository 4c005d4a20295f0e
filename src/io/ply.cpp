// PLACEHOLDER: replaced by the real PLY reader/writer before this module is called done.
#include "formats.hpp"
#include "byte_reader.hpp"

namespace adit::io::detail {
ReadResult read_ply(std::span<const std::byte>, const std::string& name) {
  fail(name, "PLY reader not built yet");
}
}  // namespace adit::io::detail
namespace adit::io::detail {
void write_ply(std::ostream&, const PointCloud&, PlyEncoding, bool) { throw WriteError("PLY writer not built yet"); }
}
