// The translation unit that builds the test files' precompiled headers (tests/CMakeLists.txt).
