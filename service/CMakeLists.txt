# Command-line front end (the HTTP service joins it here).
add_executable(cyclo
  cli/commands.cc
  cli/main.cc
)
target_link_libraries(cyclo PRIVATE cyclo::api)
