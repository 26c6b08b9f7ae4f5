# ll::report: what commands hand to people, made from the libraries: the contact sheet and HTML
# page of `layerlens figures`, the lens figures themselves (render + lens), and the MRI
# evaluation (`layerlens eval`: its datasets and targets come from a data file, eval/mri.json).
file(GLOB ll_report_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_report ${ll_report_src})
add_library(ll::report ALIAS ll_report)
target_link_libraries(ll_report PUBLIC ll::core ll::io ll::transfer ll::lens ll::render_cpu ll::mri ll::scene
                                PRIVATE nlohmann_json::nlohmann_json)
