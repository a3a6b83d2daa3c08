#!/usr/bin/env bash
# The install, end to end (CTest's install_package; cmake/install.cmake):
#  1. cmake --install of the build into a fresh temporary prefix P: the CLI,
#     the libraries, the headers and the CMake package are there;
#  2. P/bin/tetrabot runs (--version, a short simulate);
#  3. tests/install/consumer, configured with CMAKE_PREFIX_PATH=P only,
#     finds tetrabot there, compiles every installed header on its own and
#     runs one episode through the public API;
#  4. cpack -G DEB makes the two packages (tetrabot: the CLI, libtetrabot-dev:
#     the rest) into a temporary directory; dpkg-deb --info and --contents
#     check them: between them they hold exactly what step 1 installed, the
#     CLI's Depends names the package of every shared library bin/tetrabot
#     links (asked of dpkg here, apart from dpkg-shlibdeps, which wrote it),
#     the development package's Depends the package of every dependency the
#     consumer's find_package found;
#  5. dpkg -i installs both into a throw-away root (--root DIR with a copy of
#     this machine's package list, so that every Depends must be a package
#     installed here, as the build's are; its own log, no triggers, and the
#     packages have no maintainer scripts: nothing outside DIR changes), and
#     the CLI runs from there. Not as root it adds --force-not-root (dpkg
#     then installs the files as the user's), so CI needs no root for it.
# With the Python module built (PYTHON: its interpreter, PYDIR: its place
# relative to the prefix; both "none" without it), after step 3 PYTHON
# imports it from P/PYDIR alone (PYTHONPATH) and runs one short simulate;
# a third package, python3-tetrabot, holds it (its Depends: the package of
# every shared library it links, python3 and python3-numpy), and after step
# 5 it imports from the throw-away root too.
# Usage: install_test.sh BUILD SOURCE CMAKE CPACK GENERATOR CXX LIBDIR VERSION PYTHON PYDIR
set -euo pipefail
if [ $# -ne 10 ]; then
  echo "usage: $0 BUILD SOURCE CMAKE CPACK GENERATOR CXX LIBDIR VERSION PYTHON PYDIR" >&2
  exit 2
fi
build=$1 source=$2 cmake=$3 cpack=$4 generator=$5 cxx=$6 libdir=$7 version=$8 python=$9
pydir=${10}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/tetrabot-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
# runs a command quietly into LOG; on failure shows the log and fails
quiet() {
  local log=$1
  shift
  local rc=0
  "$@" >"$log" 2>&1 || rc=$?
  if [ $rc -ne 0 ]; then
    cat "$log" >&2
    fail "$* (exit $rc)"
  fi
}
# every expected path present in a file listing ($1), one path a line
expect_listed() {
  local listing=$1 what=$2
  shift 2
  for p in "$@"; do
    grep -qxF "$p" "$listing" || fail "$what lacks $p"
  done
}

echo "== cmake --install into $prefix"
quiet "$tmp/install.log" "$cmake" --install "$build" --prefix "$prefix"
(cd "$prefix" && find . -type f | sed 's|^\./||' | sort) >"$tmp/installed.txt"
expect_listed "$tmp/installed.txt" "the prefix" \
  bin/tetrabot \
  "$libdir/libtetrabot.a" "$libdir/libtetrabot_viewer.a" "$libdir/libtetrabot_report.a" \
  include/tetrabot/version.h include/tetrabot/sim/episode.h include/tetrabot/model/spec_io.h \
  "$libdir/cmake/tetrabot/tetrabotConfig.cmake" \
  "$libdir/cmake/tetrabot/tetrabotConfigVersion.cmake" \
  "$libdir/cmake/tetrabot/tetrabotTargets.cmake"
# the public headers, all of them and nothing else (src/'s stay private)
(cd "$source/include" && find tetrabot -name '*.h' | sed 's|^|include/|' | sort) >"$tmp/headers.txt"
grep '^include/' "$tmp/installed.txt" | diff "$tmp/headers.txt" - ||
  fail "the installed headers differ from include/tetrabot/"
echo "   $(wc -l <"$tmp/installed.txt") files, $(wc -l <"$tmp/headers.txt") of them headers"

echo "== the CLI from the prefix"
got=$("$prefix/bin/tetrabot" --version)
[ "$got" = "tetrabot $version" ] || fail "tetrabot --version says '$got', not 'tetrabot $version'"
"$prefix/bin/tetrabot" simulate --controller demo --duration 0.2 >"$tmp/simulate.txt" 2>&1 ||
  { cat "$tmp/simulate.txt" >&2; fail "P/bin/tetrabot simulate"; }
grep -q '^status *healthy' "$tmp/simulate.txt" || { cat "$tmp/simulate.txt" >&2; fail "simulate not healthy"; }
echo "   $got; simulate: healthy"

echo "== the consumer project against the prefix"
consumer=$tmp/consumer
quiet "$tmp/consumer-configure.log" "$cmake" -S "$source/tests/install/consumer" -B "$consumer" \
  -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
grep -E '^-- (tetrabot|[0-9]+ installed headers)' "$tmp/consumer-configure.log" | sed 's/^/   /'
found=$(sed -n 's/^tetrabot_DIR:PATH=//p' "$consumer/CMakeCache.txt")
[ "$found" = "$prefix/$libdir/cmake/tetrabot" ] || fail "the consumer found tetrabot in '$found', not in the prefix"
quiet "$tmp/consumer-build.log" "$cmake" --build "$consumer" -j"${JOBS:-2}"
"$consumer/consumer" >"$tmp/consumer.txt" 2>&1 || { cat "$tmp/consumer.txt" >&2; fail "the consumer"; }
sed 's/^/   /' "$tmp/consumer.txt"

# PYTHON imports the module from SITE (and only from there) and simulates
import_module() {
  local site=$1 log=$2
  PYTHONPATH="$site" PYTHONNOUSERSITE=1 "$python" -c '
import sys, tetrabot
site = sys.argv[1]
assert tetrabot.__file__.startswith(site + "/"), tetrabot.__file__
r = tetrabot.simulate("demo", duration=0.2)
assert r.healthy, r
print("tetrabot", tetrabot.__version__, "from", tetrabot.__file__[len(site) + 1:],
      "simulate: healthy, %.2f cm" % r.distance_cm)
' "$site" >"$log" 2>&1 || { cat "$log" >&2; fail "$python: import tetrabot from $site"; }
}
if [ "$python" != none ]; then
  echo "== the Python module from the prefix"
  module=$(cd "$prefix" && ls "$pydir"/tetrabot.*.so 2>/dev/null) || fail "no module in P/$pydir"
  import_module "$prefix/$pydir" "$tmp/python.txt"
  sed 's/^/   /' "$tmp/python.txt"
fi

echo "== cpack -G DEB"
debs=$tmp/debs
(cd "$build" && quiet "$tmp/cpack.log" "$cpack" -G DEB -B "$debs")
cli_deb=$(ls "$debs"/tetrabot_"$version"_*.deb 2>/dev/null) || fail "no tetrabot_${version}_*.deb made"
dev_deb=$(ls "$debs"/libtetrabot-dev_"$version"_*.deb 2>/dev/null) ||
  fail "no libtetrabot-dev_${version}_*.deb made"
all_debs=("$cli_deb" "$dev_deb")
if [ "$python" != none ]; then
  python_deb=$(ls "$debs"/python3-tetrabot_"$version"_*.deb 2>/dev/null) ||
    fail "no python3-tetrabot_${version}_*.deb made"
  all_debs+=("$python_deb")
fi
# a Depends field as one package name a line (alternatives split, versions dropped)
depends_of() {
  dpkg-deb --field "$1" Depends | sed 's/[,|]/\n/g' | sed 's/(.*)//; s/ //g' | grep -v '^$' | sort -u
}
# the Debian package that holds a file: dpkg knows it by one of its names
# (/lib is /usr/lib since Debian 12, and a package may name either)
package_of() {
  local path owner
  for path in "$1" "${1#/usr}" "/usr$1" "$(readlink -f "$1")"; do
    if owner=$(dpkg-query -S "$path" 2>/dev/null); then
      echo "$owner" | head -1 | sed 's/[:,].*//'
      return
    fi
  done
  fail "no Debian package holds $1"
}
for deb in "${all_debs[@]}"; do
  dpkg-deb --info "$deb" >"$tmp/info.txt" || fail "dpkg-deb --info $deb"
  for field in Package Version Architecture Maintainer Description Depends; do
    grep -q "^ $field: ." "$tmp/info.txt" || fail "$(basename "$deb") has no $field"
  done
  [ "$(dpkg-deb --field "$deb" Version)" = "$version" ] || fail "$(basename "$deb"): not version $version"
  echo "   $(basename "$deb"): Depends: $(dpkg-deb --field "$deb" Depends)"
done
# the CLI (and the Python module): each shared library the ELF file needs
# (its NEEDED entries, where ldd finds them), by its package
expect_shlib_depends() {
  local deb=$1 elf=$2 name=$3
  depends_of "$deb" >"$tmp/depends.txt"
  readelf -d "$elf" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' >"$tmp/needed.txt"
  [ -s "$tmp/needed.txt" ] || fail "readelf lists no shared library of $elf"
  while read -r lib; do
    # ("NAME => PATH (ADDRESS)"; the dynamic loader, which a module with
    # thread-local storage needs, as "PATH (ADDRESS)")
    path=$(ldd "$elf" | awk -v l="$lib" '$1 == l && $3 ~ /^\// { print $3 }
      $1 ~ /^\// && $2 ~ /^\(/ && substr($1, length($1) - length(l)) == "/" l { print $1 }')
    [ -n "$path" ] || fail "ldd does not find $lib"
    pkg=$(package_of "$path")
    grep -qxF "$pkg" "$tmp/depends.txt" || fail "$name's Depends lacks $pkg ($lib)"
  done <"$tmp/needed.txt"
  echo "   $name depends on the package of each of its $(wc -l <"$tmp/needed.txt") shared libraries"
}
expect_shlib_depends "$cli_deb" "$prefix/bin/tetrabot" tetrabot
if [ "$python" != none ]; then
  expect_shlib_depends "$python_deb" "$prefix/$module" python3-tetrabot
  for pkg in python3 python3-numpy; do
    grep -qxF "$pkg" "$tmp/depends.txt" || fail "python3-tetrabot's Depends lacks $pkg"
  done
fi
# the development files: every package configuration the consumer's
# find_package(tetrabot) found, and ODE's pkg-config library, by its package
depends_of "$dev_deb" >"$tmp/dev-depends.txt"
for var in Eigen3_DIR nlohmann_json_DIR yaml-cpp_DIR TBB_DIR mujoco_DIR pkgcfg_lib_ODE_ode \
           MPI_CXX_HEADER_DIR; do
  value=$(sed -n "s/^$var:[A-Z]*=//p" "$consumer/CMakeCache.txt")
  case $var in
    mujoco_DIR) [ -n "$value" ] || { grep -q 'MuJoCo OFF' "$tmp/consumer-configure.log" && continue; } ;;
    MPI_CXX_HEADER_DIR) [ -n "$value" ] || { grep -q 'MPI OFF' "$tmp/consumer-configure.log" && continue; } ;;
  esac
  if [ -z "$value" ] || [ ! -e "$value" ]; then
    fail "the consumer's CMakeCache.txt has no $var"
  fi
  case $var in
    MPI_CXX_HEADER_DIR) file=$value/mpi.h ;;
    *_DIR) file=$(find "$value" -maxdepth 1 -name '*onfig.cmake' | head -1) ;;
    *) file=$value ;;
  esac
  pkg=$(package_of "$file")
  grep -qxF "$pkg" "$tmp/dev-depends.txt" || fail "libtetrabot-dev's Depends lacks $pkg ($var: $file)"
done
grep -qxF pkgconf "$tmp/dev-depends.txt" || fail "libtetrabot-dev's Depends lacks pkgconf"
echo "   libtetrabot-dev depends on the package of each dependency the consumer found"
# the contents: both packages together hold what cmake --install installed, under /usr
# (each package's files, one path a line)
contents_of() {
  dpkg-deb --contents "$1" >"$tmp/contents.txt" || fail "dpkg-deb --contents $1"
  awk '$1 !~ /^d/ { print $6 }' "$tmp/contents.txt" | sed 's|^\./usr/||' | sort
}
contents_of "$cli_deb" >"$tmp/cli-files.txt"
contents_of "$dev_deb" >"$tmp/dev-files.txt"
: >"$tmp/python-files.txt"
if [ "$python" != none ]; then
  contents_of "$python_deb" >"$tmp/python-files.txt"
  expect_listed "$tmp/python-files.txt" python3-tetrabot "$module"
fi
expect_listed "$tmp/cli-files.txt" "the tetrabot package" bin/tetrabot
expect_listed "$tmp/dev-files.txt" "libtetrabot-dev" "$libdir/libtetrabot.a" \
  include/tetrabot/sim/episode.h "$libdir/cmake/tetrabot/tetrabotConfig.cmake"
sort "$tmp/cli-files.txt" "$tmp/dev-files.txt" "$tmp/python-files.txt" >"$tmp/packaged.txt"
diff "$tmp/installed.txt" "$tmp/packaged.txt" || fail "the packages' files differ from the prefix's"
echo "   dpkg-deb --contents: the packages hold the prefix's $(wc -l <"$tmp/packaged.txt") files under /usr"

echo "== dpkg -i into a throw-away root"
root=$tmp/root
not_root=()
[ "$(id -u)" -eq 0 ] || not_root=(--force-not-root)
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers"
cp /var/lib/dpkg/status "$root/var/lib/dpkg/status"
quiet "$tmp/dpkg.log" dpkg --root="$root" --log="$tmp/dpkg-actions.log" --no-triggers \
  "${not_root[@]}" -i "${all_debs[@]}"
packages=(tetrabot libtetrabot-dev)
[ "$python" = none ] || packages+=(python3-tetrabot)
for p in "${packages[@]}"; do
  [ "$(dpkg-query --root="$root" -W -f='${Status}' "$p")" = "install ok installed" ] ||
    fail "dpkg did not install $p into the throw-away root"
done
got=$("$root/usr/bin/tetrabot" --version) || fail "tetrabot from the throw-away root"
[ "$got" = "tetrabot $version" ] || fail "the root's tetrabot --version says '$got'"
[ -f "$root/usr/$libdir/cmake/tetrabot/tetrabotConfig.cmake" ] || fail "no tetrabotConfig.cmake in the root"
echo "   ${packages[*]} installed ${not_root[*]} (their Depends all installed here); usr/bin/tetrabot runs: $got"
if [ "$python" != none ]; then
  import_module "$root/usr/$pydir" "$tmp/root-python.txt"
  echo "   $(cat "$tmp/root-python.txt")"
fi
echo "checked the Debian packages by: dpkg -i into a throw-away root, and dpkg-deb --info, --contents"
echo "install_package: all checks passed"
