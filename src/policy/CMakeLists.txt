# stride_policy: the policy observation shared by the learning environment and the deployed
# controller, the MLP evaluator of exported policies, and `controller.type: hlip_policy`.
add_library(stride_policy STATIC observation.cpp mlp.cpp policy_controller.cpp)
target_link_libraries(stride_policy PUBLIC stride_control stride_registry Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json)
