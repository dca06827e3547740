# Airframes in and out of flight stacks and simulators (issue 16): attached to the engine library.
target_sources(mavrisk_core PRIVATE
  exchange.cpp
  px4.cpp
  ardupilot.cpp
  sdf.cpp
)
