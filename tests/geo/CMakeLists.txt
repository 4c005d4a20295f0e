find_package(nlohmann_json 3.11 REQUIRED)
adit_test_dir(geo adit_geo nlohmann_json::nlohmann_json)
