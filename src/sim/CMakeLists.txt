# Component `sim`: procedural mines, sensor models and scenario output (adit-map simulate).
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
adit_component(sim PUBLIC_LIBS adit_io Eigen3::Eigen
               PRIVATE_LIBS embree nlohmann_json::nlohmann_json GeographicLib::GeographicLib
                            Threads::Threads)
