// PLACEHOLDER: replaced by the real LAS reader/writer before this module is called done.
#include "formats.hpp"
#include "byte_reader.hpp"

namespace adit::io::detail {
ReadResult read_las(std::span<const std::byte>, const std::string& name) {
  fail(name, "LAS reader not built yet");
}
}  // namespace adit::io::detail
namespace adit::io::detail {
void write_las(std::ostream&, const PointCloud&, const WriteOptions&) { throw WriteError("LAS writer not built yet"); }
}
