// Force-included into hepatica_core in the clang fuzz build only.
// Debian's ITK 5.2 was configured with GCC and its itk_compiler_detection.h
// knows only GCC ("#error Unsupported compiler" under clang). Including it
// once here while clang poses as a recent GCC sets its include guard and
// feature macros (clang 14 has every C++ feature they describe).
#pragma once
#pragma push_macro("__clang__")
#pragma push_macro("__GNUC__")
#pragma push_macro("__GNUC_MINOR__")
#undef __clang__
#undef __GNUC__
#undef __GNUC_MINOR__
#define __GNUC__ 12
#define __GNUC_MINOR__ 2
#include <itk_compiler_detection.h>
#pragma pop_macro("__GNUC_MINOR__")
#pragma pop_macro("__GNUC__")
#pragma pop_macro("__clang__")
