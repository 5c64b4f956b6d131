# icarus_core: numerics with no knowledge of ejection seats (frames, tables,
# atmosphere, integrators).
add_library(icarus_core
  core/frames.cpp
  core/table.cpp
  core/atmosphere.cpp
  core/ode.cpp
  core/hybrid.cpp
)
target_include_directories(icarus_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(icarus_core PUBLIC Eigen3::Eigen fmt::fmt)
target_compile_options(icarus_core PRIVATE ${ICARUS_HOT_CODE_OPT})

# icarus_sim: the TR-3098 model: bodies, force elements, carriers, events,
# configuration loading and simulate().
add_library(icarus_sim
  bodies/rigid_body.cpp
  carriers/carrier.cpp
  forces/seat_forces.cpp
  components/seat_man_dynamics.cpp
  seat/seat_man_body.cpp
  forces/parachute.cpp
  forces/elastic_line.cpp
  forces/harness.cpp
  analysis/dri.cpp
  analysis/descent.cpp
  config/yaml_reader.cpp
  config/loader.cpp
  params.cpp
  components/seat_recorder.cpp
  components/assembly.cpp
  components/carrier.cpp
  components/man_alone.cpp
  components/recovery_chute.cpp
  components/drogue.cpp
  components/word.cpp
  components/sequencer.cpp
  components/seat_alone.cpp
  components/rigid_body.cpp
  components/canopy.cpp
  components/line.cpp
  components/harness.cpp
  components/twist.cpp
  components/altitude_switch.cpp
  components/harness_damper.cpp
  components/ejection_seat.cpp
  simulate.cpp
  trajectory.cpp
)
target_include_directories(icarus_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(icarus_sim PUBLIC icarus_core yaml-cpp fmt::fmt)
target_compile_options(icarus_sim PRIVATE ${ICARUS_HOT_CODE_OPT})
