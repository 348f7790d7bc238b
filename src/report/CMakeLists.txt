# Placeholder until this part lands: an empty interface target so apps/ can link to it.
add_library(wavetank_report INTERFACE)
target_link_libraries(wavetank_report INTERFACE wavetank_core)
