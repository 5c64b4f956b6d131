#pragma once
// fast-cpp-csv-parser (libfccp-dev, one header). It copies file names with strncpy,
// which g++ 12 flags when inlined; clang has no such warning group (and warns of the
// unknown one), so the pragma is g++'s alone.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#endif
#include <libfccp/csv.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
