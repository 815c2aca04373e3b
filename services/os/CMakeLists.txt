# vigil_os: what every vigil process shares with the operating system: Ctrl-C as a StopCondition
# (scoped_interrupt) and the process log (spdlog to stderr). No DDS, no Protobuf.
add_library(vigil_os STATIC scoped_interrupt.cc process_log.cc)
target_link_libraries(vigil_os PUBLIC vigil_core spdlog::spdlog)
vigil_warnings(vigil_os)
