add_library(jamflow_campaign
  atomic_file.cpp
  campaign_loader.cpp
  execute.cpp
  index_changes.cpp
  index_line.cpp
  local_executor.cpp
  plan.cpp
  plan_speed.cpp
  problems.cpp
  run_identity.cpp
  run_lock.cpp
  run_resolution.cpp
  run_state.cpp
  sha256.cpp
  slurm_executor.cpp
  slurm_queue.cpp
  status.cpp
  sweep_expansion.cpp
  table_csv.cpp
  table_by_point.cpp
  worker.cpp
  workspace_index.cpp
  workspace_reader.cpp
  workspace_writer.cpp)
target_include_directories(jamflow_campaign PUBLIC ${CMAKE_SOURCE_DIR})
# The public headers: what reports/, app/ and other users include. The rest of campaign/*.hpp
# is internal (tests and bench/bench_status reach into it on purpose).
target_sources(jamflow_campaign PUBLIC FILE_SET HEADERS BASE_DIRS ${CMAKE_SOURCE_DIR}
  FILES campaign.hpp atomic_file.hpp)
target_link_libraries(jamflow_campaign
  PUBLIC jamflow_sim nlohmann_json::nlohmann_json jamflow_options
  PRIVATE jamflow_hdf5 jamflow_version fmt::fmt Threads::Threads)
