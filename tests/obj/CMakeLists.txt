# OBJ export: hand-built scenes, the exact text written and the diagnostics.
asekit_test(test_obj SOURCES test_obj_export.cpp DEPS asekit_obj)
