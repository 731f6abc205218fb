# asekit_text and core/text.h's UTF-8 helpers: detection, conversion, folding, URIs.
asekit_test(test_text SOURCES test_encoding.cpp DEPS asekit_text asekit_core)
