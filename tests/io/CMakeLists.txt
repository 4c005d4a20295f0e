find_package(nlohmann_json 3.11 REQUIRED)
adit_test_dir(io adit_io nlohmann_json::nlohmann_json)
