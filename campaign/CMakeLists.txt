add_library(jamflow_campaign
  campaign_stub.cpp)
target_include_directories(jamflow_campaign PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jamflow_campaign
  PUBLIC jamflow_sim nlohmann_json::nlohmann_json jamflow_options
  PRIVATE jamflow_hdf5 jamflow_version fmt::fmt Threads::Threads)
