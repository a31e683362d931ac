#!/usr/bin/env bash
# The Debian package (issue 12): `cpack -G DEB` makes biped_<version>_<arch>.deb with the program,
# data, docs, headers, libraries and CMake package under /usr, runtime dependencies from
# dpkg-shlibdeps; unpacked anywhere (dpkg-deb -x), its program finds the data beside itself.
#   deb_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fail() { echo "deb test: $*" >&2; exit 1; }
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out") > "$work/cpack.log" 2>&1 \
  || { cat "$work/cpack.log"; fail "cpack -G DEB failed"; }
debs=("$work"/out/biped_*.deb)
[ -f "${debs[0]}" ] || { cat "$work/cpack.log"; fail "cpack made no biped_*.deb"; }
deb=${debs[0]}
echo "package: $(basename "$deb") ($(du -k "$deb" | cut -f1) kB)"
dpkg-deb -f "$deb" Package Version Architecture Depends
depends=$(dpkg-deb -f "$deb" Depends)
for d in libsimbody python3-matplotlib python3-numpy python3-pil python3-h5py libhdf5 libnlopt; do
  grep -q "$d" <<< "$depends" || fail "Depends lacks $d: $depends"
done
dpkg-deb -c "$deb" | awk '{print $NF}' > "$work/contents.txt"
for f in ./usr/bin/biped ./usr/share/biped/biped/robots/rabbit.toml ./usr/share/biped/controllers/gains/rabbit.toml \
         ./usr/share/biped/experiments/scenarios/paper.toml ./usr/lib/cmake/biped/bipedConfig.cmake \
         ./usr/include/biped/controllers/plugin_api.hpp ./usr/share/doc/biped/installing.md \
         ./usr/share/doc/biped/copyright ./usr/share/doc/biped/LICENSE; do
  grep -qx "$f" "$work/contents.txt" || fail "the package lacks $f"
done
dpkg-deb -x "$deb" "$work/root"
# The licence, where Debian tools look for it: the machine-readable copyright names it, and the
# full text beside it is Apache-2.0's.
grep -qx "License: Apache-2.0" "$work/root/usr/share/doc/biped/copyright" || fail "copyright does not name Apache-2.0"
grep -q "Apache License" "$work/root/usr/share/doc/biped/LICENSE" && grep -q "Version 2.0, January 2004" "$work/root/usr/share/doc/biped/LICENSE" \
  || fail "the packaged LICENSE is not the Apache License 2.0"
version=$("$work/root/usr/bin/biped" --version)
echo "$version"
[ "$(sed -n 2p <<< "$version")" = "data: $(cd "$work/root/usr/share/biped" && pwd -P)" ] || fail "the unpacked program does not read its data beside itself"
[ "$(sed -n 3p <<< "$version")" = "licence: Apache-2.0" ] || fail "biped --version does not name the licence"
"$work/root/usr/bin/biped" model --robot "$work/root/usr/share/biped/biped/robots/rabbit.toml" --q 0,0,0,0,0 > /dev/null \
  || fail "the unpacked program cannot evaluate RABBIT"
echo "deb test passed"
