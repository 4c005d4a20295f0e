// PLACEHOLDER: replaced by the real PCD reader/writer before this module is called done.
#include "formats.hpp"
#include "byte_reader.hpp"

namespace adit::io::detail {
ReadResult read_pcd(std::span<const std::byte>, const std::string& name) {
  fail(name, "PCD reader not built yet");
}
}  // namespace adit::io::detail
namespace adit::io::detail {
void write_pcd(std::ostream&, const PointCloud&, PcdEncoding) { throw WriteError("PCD writer not built yet"); }
}
