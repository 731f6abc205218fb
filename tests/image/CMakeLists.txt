# Image decoding (stb formats, DDS), PNG encoding, the golden metric, contact sheets.
asekit_test(test_image SOURCES test_image.cpp DEPS asekit_image)
