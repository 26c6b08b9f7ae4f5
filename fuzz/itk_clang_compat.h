// Force-included (clang -include) into every C++ file of the fuzz build, so that clang can
// compile ll::io's and ll::mri's ITK code. Debian's ITK 5.2 ships an itk_compiler_detection.h that
// knows only GCC ("#error Unsupported compiler" under clang, although ITK supports clang). Here it
// is read once with clang's identity hidden and GCC 12's shown; its include guard then makes
// every later #include of it a no-op. Clang 14 has every C++ feature the GCC 12 table claims.
#pragma once
#if defined(__cplusplus) && defined(__clang__) && __has_include(<itk_compiler_detection.h>)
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
#endif
