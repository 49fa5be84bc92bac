#!/usr/bin/env bash
# The C side of the project: build libpsmodel, build and run the C/C++ examples with
# CTest (linked against the shared and the static library, each also under valgrind
# memcheck: 0 errors, 0 definite or indirect leaks, and built with AddressSanitizer +
# UndefinedBehaviorSanitizer), check the header alone in C99,
# C11, C++11 and C++17 with -Wall -Wextra -pedantic -Werror, check the SONAME
# (libpsmodel.so.<major>), install to a temporary prefix (libpsmodel.so.X.Y.Z and its two
# symlinks) and build an example out of tree against it with find_package(psmodel) and
# with pkg-config.
#
# Needs cargo, cmake (3.16+), a C and a C++ compiler with binutils (nm, readelf),
# valgrind and pkg-config (.ci/run installs them). Work files go to a temporary directory, removed at the end
# (set PSM_C_KEEP=1 to keep it). Runs in about two minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

for tool in cargo cmake ctest cc c++ valgrind pkg-config nm readelf; do
  command -v "$tool" >/dev/null || { echo "test-c.sh: $tool is missing" >&2; exit 1; }
done

work="$(mktemp -d "${TMPDIR:-/tmp}/psmodel-c.XXXXXX")"
if [ "${PSM_C_KEEP:-0}" != 1 ]; then
  trap 'rm -rf "$work"' EXIT
else
  echo "work directory: $work"
fi
jobs="$(nproc 2>/dev/null || echo 2)"

echo "== cargo build --release -p psmodel-capi (libpsmodel.so, libpsmodel.a)"
cargo build --release -p psmodel-capi
libdir="${CARGO_TARGET_DIR:-$root/target}/release"
version="$(sed -n 's/^version = "\(.*\)"/\1/p' capi/Cargo.toml | head -1)"
soname="libpsmodel.so.${version%%.*}"   # capi/build.rs: libpsmodel.so.<major>
# Every function of the header is exported, and nothing else with the prefix.
diff <(grep -oE '^[A-Za-z].*[ *](psm_[a-z_0-9]+)\(' include/psmodel.h \
         | grep -oE 'psm_[a-z_0-9]+' | sort) \
     <(nm -D --defined-only "$libdir/libpsmodel.so" | grep -oE ' psm_[a-z_0-9]+$' \
         | tr -d ' ' | sort) \
  || { echo "header and libpsmodel.so exports differ" >&2; exit 1; }

echo "== linking by hand against the build tree (the commands of examples_c/README.md)"
# As a new user would: no symlink made by hand, run straight from the build tree.
cc -std=c99 examples_c/point.c -I"$root/include" -L"$libdir" -lpsmodel \
   -Wl,-rpath,"$libdir" -lm -o "$work/point_by_hand"
"$work/point_by_hand" >/dev/null
cc -std=c99 examples_c/point.c -I"$root/include" "$libdir/libpsmodel.a" \
   -lpthread -ldl -lm -lrt -lutil -lgcc_s -o "$work/point_by_hand_static"
"$work/point_by_hand_static" >/dev/null

echo "== CMake: configure, build, CTest (shared + static, valgrind memcheck, ASan + UBSan)"
cmake -S examples_c -B "$work/build" -DPSMODEL_MEMCHECK=ON -DPSMODEL_SANITIZE=ON \
  -DPSMODEL_LIBRARY_DIR="$libdir"
cmake --build "$work/build" --parallel "$jobs"
ctest --test-dir "$work/build" --output-on-failure --parallel "$jobs"

echo "== the shared and the static examples really link differently"
# (ldd's output is taken whole first: `ldd | grep -q` can fail under pipefail when grep
# exits early and ldd gets SIGPIPE.)
loaded="$(ldd "$work/build/point_shared")"
grep -q "$soname => $work/build/psmodel-runtime/$soname" <<<"$loaded" \
  || { echo "point_shared does not load $soname from the build tree:" >&2;
       echo "$loaded" >&2; exit 1; }
loaded="$(ldd "$work/build/point_static")"
if grep -q 'libpsmodel' <<<"$loaded"; then
  echo "point_static depends on libpsmodel.so" >&2; exit 1
fi

echo "== cmake --install to a temporary prefix"
prefix="$work/prefix"
cmake --install "$work/build" --prefix "$prefix"
for f in include/psmodel.h lib/libpsmodel.so lib/libpsmodel.a lib/pkgconfig/psmodel.pc \
         lib/cmake/psmodel/psmodelConfig.cmake lib/cmake/psmodel/psmodelConfigVersion.cmake; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f" >&2; exit 1; }
done
# The Linux layout: the file libpsmodel.so.X.Y.Z (SONAME libpsmodel.so.X, from build.rs),
# libpsmodel.so.X -> libpsmodel.so.X.Y.Z for the loader, libpsmodel.so -> libpsmodel.so.X
# for the linker.
[ -f "$prefix/lib/libpsmodel.so.$version" ] && [ ! -L "$prefix/lib/libpsmodel.so.$version" ] \
  || { echo "not installed as a file: lib/libpsmodel.so.$version" >&2; exit 1; }
[ "$(readlink "$prefix/lib/$soname")" = "libpsmodel.so.$version" ] \
  || { echo "lib/$soname is not a symlink to libpsmodel.so.$version" >&2; exit 1; }
[ "$(readlink "$prefix/lib/libpsmodel.so")" = "$soname" ] \
  || { echo "lib/libpsmodel.so is not a symlink to $soname" >&2; exit 1; }
# check_soname.cmake LIBRARY [PROGRAM]: the SONAME, and what PROGRAM records.
check_soname() {
  cmake -DDUMP="$(command -v readelf)" -DLIBRARY="$1" \
        -DSONAME="$soname" ${2:+-DPROGRAM="$2"} -P examples_c/check_soname.cmake
}
check_soname "$prefix/lib/libpsmodel.so.$version"

echo "== out of tree with find_package(psmodel)"
cmake -S examples_c/installed -B "$work/installed" -DCMAKE_PREFIX_PATH="$prefix"
cmake --build "$work/installed" --parallel "$jobs"
ctest --test-dir "$work/installed" --output-on-failure
check_soname "$prefix/lib/libpsmodel.so.$version" "$work/installed/point_psmodel"

echo "== out of tree with pkg-config and cc"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
[ "$(pkg-config --modversion psmodel)" = "$version" ] \
  || { echo "psmodel.pc version differs from Cargo.toml" >&2; exit 1; }
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -pedantic -Werror -o "$work/point_pkgconfig" examples_c/point.c \
  $(pkg-config --cflags --libs psmodel) -lm -Wl,-rpath,"$prefix/lib"
"$work/point_pkgconfig"
check_soname "$prefix/lib/libpsmodel.so.$version" "$work/point_pkgconfig"
# Loaded through the installed symlink, also under valgrind.
valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
  --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect --quiet \
  "$work/point_pkgconfig"
# Static: the archive by path, with the system libraries from Libs.private.
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -pedantic -Werror -o "$work/point_pkgconfig_static" \
  examples_c/point.c $(pkg-config --cflags psmodel) "$prefix/lib/libpsmodel.a" \
  $(pkg-config --static --libs-only-l psmodel | sed 's/-lpsmodel//')
"$work/point_pkgconfig_static"

echo "== test-c.sh: all passed"
