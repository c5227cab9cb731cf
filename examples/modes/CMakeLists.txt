# arms_modes: the paper's trajectory mode against the no-overshoot mode,
# written as CSV for docs/make_modes_figure.py (docs/figures/modes.png).
add_executable(arms_modes modes.cpp)
target_link_libraries(arms_modes PRIVATE arms::control arms_project_options)
