# Airframes in and out of flight stacks and simulators (docs/flight-stacks.md): PX4, ArduPilot, Gazebo SDF.
add_library(mavrisk_exchange STATIC
  exchange.cpp
  px4.cpp
  ardupilot.cpp
  sdf.cpp
)
target_link_libraries(mavrisk_exchange PUBLIC mavrisk_analysis)
