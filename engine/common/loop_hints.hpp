#pragma once
// Before a loop whose iterations are independent (a kernel's output is one of its inputs or disjoint from them), so GCC
// vectorises it without a runtime alias check. Nothing for clang: it builds only the sanitizer and fuzz presets, at -O1,
// where a vectorisation hint it cannot honour is a warning (-Werror).
#if defined(__clang__)
#define NNM_INDEPENDENT_ITERATIONS
#else
#define NNM_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#endif
