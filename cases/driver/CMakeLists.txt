# cases/driver/: the run machinery every case binary shares (see run_support.hpp for what it owns).
add_library(lbstall_driver cli.cpp run_support.cpp checkpoint.cpp body_flow.cpp body_output.cpp airfoil.cpp)
target_include_directories(lbstall_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lbstall_driver PUBLIC lbstall_io lbstall_boundary PRIVATE CLI11::CLI11)
target_compile_definitions(lbstall_driver PRIVATE LBSTALL_VERSION_STRING="${LBSTALL_VERSION_STRING}")
