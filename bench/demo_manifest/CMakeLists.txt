# Issue 6's acceptance measured through the real binaries (run_demo_manifest.py): every
# section of the committed demo manifest, uploaded by the real `adit` client in every
# supported format (binary and ASCII PCD, LAS 1.4, PLY, XYZ) to the real adit-server on the
# packed demo map, must localize within 0.1 m / 0.5 deg of the simulator's truth or come back
# `ambiguous`; negatives must come back not localized. CTest runs it
# (tests/demo_manifest: demo_manifest_every_format_through_server); bench/README.md has the
# command to run it by hand.
add_executable(convert_cloud convert_cloud.cpp)
target_link_libraries(convert_cloud PRIVATE adit_io)
adit_target_defaults(convert_cloud)
