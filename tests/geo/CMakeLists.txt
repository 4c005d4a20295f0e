adit_test_dir(geo adit_geo)
