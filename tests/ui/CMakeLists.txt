# The sample app's settings window (Dear ImGui): its controls, a click, and overlay.ui's drawing.
engine_add_test(ui_tests LABELS gpu SOURCES ui_test.cpp LIBS sample_common)
