# The whole kiosk on the recorded sessions: how soon she answers a visitor (paced replay), see
# bench/README.md "Responsiveness".
add_executable(bench_responsiveness bench_responsiveness.cpp)
target_link_libraries(bench_responsiveness PRIVATE dubravka_kiosk dubravka_core)
dubravka_target_defaults(bench_responsiveness)
