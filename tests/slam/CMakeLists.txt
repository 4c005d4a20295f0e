adit_test_dir(slam adit_slam adit_sim)
