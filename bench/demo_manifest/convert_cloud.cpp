// convert_cloud IN OUT [--pcd-ascii]: rewrites a point cloud in the format of OUT's
// extension with Adit's own readers and writers (a test tool: the demo sections are PCD,
// run_demo_manifest.py sends each one as LAS, PCD, PLY and XYZ too).
#include <cstdio>
#include <exception>
#include <string>

#include "adit/io/read.hpp"
#include "adit/io/write.hpp"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4 || (argc == 4 && std::string(argv[3]) != "--pcd-ascii")) {
    std::fprintf(stderr, "usage: %s IN OUT [--pcd-ascii]\n", argv[0]);
    return 2;
  }
  try {
    const adit::io::ReadResult in = adit::io::read_cloud(argv[1]);
    adit::io::WriteOptions options;
    if (argc == 4) options.pcd = adit::io::PcdEncoding::ascii;
    adit::io::write_cloud(argv[2], in.cloud, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "convert_cloud: %s\n", e.what());
    return 1;
  }
  return 0;
}
