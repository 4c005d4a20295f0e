// PLACEHOLDER: replaced by the real XYZ reader/writer before this module is called done.
#include "formats.hpp"
#include "byte_reader.hpp"

namespace adit::io::detail {
ReadResult read_xyz(std::span<const std::byte>, const std::string& name) {
  fail(name, "XYZ reader not built yet");
}
}  // namespace adit::io::detail
namespace adit::io::detail {
void write_xyz(std::ostream&, const PointCloud&) { throw WriteError("XYZ writer not built yet"); }
}
