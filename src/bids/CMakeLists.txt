# ll::bids: BIDS datasets in, BIDS-Derivatives out (`layerlens bids`): discovery honouring
# .bidsignore, entity parsing and derivative names, the participant level (the MRI pipeline per
# T1w scan) and the group level (volumes, robust z-score outliers, the HTML report).
file(GLOB ll_bids_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_bids ${ll_bids_src})
add_library(ll::bids ALIAS ll_bids)
target_link_libraries(ll_bids PUBLIC ll::core PRIVATE ll::io ll::mri ll::scene ll::report nlohmann_json::nlohmann_json)
