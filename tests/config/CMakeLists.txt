stride_add_test(config_test SOURCES config_test.cpp robot_description_test.cpp
                LIBS stride_config stride_model)
