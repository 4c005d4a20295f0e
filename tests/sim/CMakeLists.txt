find_package(nlohmann_json 3.11 REQUIRED)
adit_test_dir(sim adit_sim nlohmann_json::nlohmann_json)
