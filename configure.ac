# configure.ac for apogee: a multi-stage rocket trajectory simulator and report generator.
AC_PREREQ([2.69])
AC_INIT([apogee], [0.1.0], [], [apogee])
AC_CONFIG_SRCDIR([src/core/flight.c])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([-Wall -Werror foreign subdir-objects])
AM_SILENT_RULES([yes])

# The compiler and its system extensions come first: LT_INIT, AM_PROG_AR and every check
# below compile test programs, and they must see the same feature macros as the build
# (autoconf warns "AC_COMPILE_IFELSE was called before AC_USE_SYSTEM_EXTENSIONS" otherwise).
AC_PROG_CC
AC_USE_SYSTEM_EXTENSIONS
AM_PROG_AR
LT_INIT([disable-shared])

# The core is C11; we ask for it explicitly rather than rely on the compiler default.
CFLAGS="$CFLAGS -std=c11"
AC_MSG_CHECKING([whether $CC accepts -std=c11])
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([[_Static_assert(1, "c11");]], [[]])],
  [AC_MSG_RESULT([yes])],
  [AC_MSG_RESULT([no]); AC_MSG_ERROR([a C11 compiler is required])])

AC_ARG_ENABLE([werror],
  [AS_HELP_STRING([--enable-werror], [treat compiler warnings as errors (CI does)])],
  [], [enable_werror=no])
WARN_CFLAGS="-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wformat=2 -Wvla -Wno-format-truncation"
AS_IF([test "x$enable_werror" = xyes], [WARN_CFLAGS="$WARN_CFLAGS -Werror"])
AC_SUBST([WARN_CFLAGS])

# --enable-sanitizers: AddressSanitizer and UndefinedBehaviorSanitizer on everything built,
# stopping at the first report (CI runs make check so, in a separate build).
AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with -fsanitize=address,undefined -fno-sanitize-recover=all])],
  [], [enable_sanitizers=no])
AS_IF([test "x$enable_sanitizers" = xyes], [
  SANITIZE_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  CFLAGS="$CFLAGS $SANITIZE_FLAGS"
  LDFLAGS="$LDFLAGS $SANITIZE_FLAGS"
  AC_MSG_CHECKING([whether $CC links with $SANITIZE_FLAGS])
  AC_LINK_IFELSE([AC_LANG_PROGRAM([[]], [[]])],
    [AC_MSG_RESULT([yes])],
    [AC_MSG_RESULT([no]); AC_MSG_ERROR([--enable-sanitizers: $CC cannot build with $SANITIZE_FLAGS])])
])

# make fuzz: libFuzzer harnesses (tests/fuzz/) need clang with -fsanitize=fuzzer. They are
# compiled by FUZZ_CC from the sources, whatever CC builds the rest.
AC_ARG_VAR([FUZZ_CC], [clang with libFuzzer, for make fuzz (default: clang if it links -fsanitize=fuzzer)])
AS_IF([test -z "$FUZZ_CC"], [AC_CHECK_PROGS([FUZZ_CC], [clang clang-14])])
have_fuzz=no
AS_IF([test -n "$FUZZ_CC"], [
  AC_MSG_CHECKING([whether $FUZZ_CC builds libFuzzer harnesses with ASan and UBSan])
  cat > conftest-fuzz.c <<_ACEOF
#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }
_ACEOF
  AS_IF([$FUZZ_CC -fsanitize=fuzzer,address,undefined conftest-fuzz.c -o conftest-fuzz$EXEEXT >&AS_MESSAGE_LOG_FD 2>&1],
    [have_fuzz=yes])
  rm -f conftest-fuzz.c conftest-fuzz$EXEEXT
  AC_MSG_RESULT([$have_fuzz])
])
AM_CONDITIONAL([HAVE_FUZZ], [test "x$have_fuzz" = xyes])

AC_SEARCH_LIBS([sqrt], [m])
AC_SEARCH_LIBS([pthread_create], [pthread])

PKG_PROG_PKG_CONFIG
PKG_CHECK_MODULES([INIH], [inih])
PKG_CHECK_MODULES([EXPAT], [expat >= 2.2])
PKG_CHECK_MODULES([CAIRO], [cairo >= 1.14 cairo-pdf cairo-svg])
PKG_CHECK_MODULES([PNG], [libpng >= 1.6])
PKG_CHECK_MODULES([CHECK], [check >= 0.11])

# The GSL peer of `make bench` (bench/bench_peers): optional, a benchmark dependency only,
# never linked into apogee or its libraries (Debian: apt-get install libgsl-dev).
PKG_CHECK_MODULES([GSL], [gsl], [have_gsl=yes], [have_gsl=no])
AM_CONDITIONAL([HAVE_GSL], [test "x$have_gsl" = xyes])
AC_MSG_NOTICE([GSL peer of make bench: $have_gsl])

# --with-mpi: an apogee whose `dispersion` spreads its samples over MPI ranks (mpirun -np N
# apogee dispersion ...), the results the same bytes as one process's (Debian:
# apt-get install libopenmpi-dev openmpi-bin). Off by default; `auto` uses it when found.
AC_ARG_WITH([mpi],
  [AS_HELP_STRING([--with-mpi@<:@=yes|no|auto@:>@], [spread dispersions over MPI ranks (Open MPI; default no)])],
  [], [with_mpi=no])
have_mpi=no
AS_IF([test "x$with_mpi" != xno], [
  PKG_CHECK_MODULES([MPI], [mpi-c], [have_mpi=yes],
    [AS_IF([test "x$with_mpi" = xyes], [AC_MSG_ERROR([--with-mpi: Open MPI not found (apt-get install libopenmpi-dev openmpi-bin)])])])
])
AS_IF([test "x$have_mpi" = xyes], [AC_DEFINE([AP_HAVE_MPI], [1], [Define to build dispersions over MPI ranks.])])
AM_CONDITIONAL([HAVE_MPI], [test "x$have_mpi" = xyes])
AC_SUBST([HAVE_MPI_TEXT], [$have_mpi])
AC_PATH_PROG([MPIRUN], [mpirun])
AC_MSG_NOTICE([MPI dispersions: $have_mpi])

# The report's manifest names the compiler and flags the program was built with: the first
# line of $CC --version and the final CFLAGS (without quotes and backslashes, which the C
# string would need escaped).
AP_COMPILER=$($CC --version 2>/dev/null | sed 1q | tr -d '"\\')
AS_IF([test -z "$AP_COMPILER"], [AP_COMPILER="$CC"])
AP_CFLAGS_TEXT=$(printf '%s' "$CFLAGS" | tr -d '"\\')
AC_DEFINE_UNQUOTED([AP_COMPILER], ["$AP_COMPILER"], [The compiler, as the first line of its --version.])
AC_DEFINE_UNQUOTED([AP_CFLAGS], ["$AP_CFLAGS_TEXT"], [The CFLAGS the program was built with.])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT
