find_package(nlohmann_json 3.11 REQUIRED)
adit_test_dir(slam adit_slam adit_sim nlohmann_json::nlohmann_json)
