#!/usr/bin/env bash
# Builds the mhm:local image without pulling anything: a root filesystem made
# of the binaries this project built, the shared libraries they load (from
# ldd, plus the NSS modules glibc opens at run time to resolve compose service
# names), a shell for debugging, the plant and workload files; then
# `docker import`. Usage: docker/build-image.sh [BUILD_DIR] [TAG]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tag=${2:-mhm:local}
bins=(mhm_manager mhmctl mhm_loadgen mhm_linear_element mhm_carousel mhm_player mhm_switching_matrix mhm_dashboard)
for b in "${bins[@]}"; do
  [ -x "$build/bin/$b" ] || { echo "build-image: $build/bin/$b is missing (build first: .ci/build)" >&2; exit 1; }
done
command -v docker >/dev/null || { echo "build-image: no docker client" >&2; exit 1; }

root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
mkdir -p "$root"/{usr/local/bin,bin,etc,tmp,data,opt/mhm/workloads,dev/shm}
chmod 1777 "$root/tmp"

# Binaries, stripped: the image carries no debug info.
for b in "${bins[@]}"; do strip --strip-unneeded -o "$root/usr/local/bin/$b" "$build/bin/$b"; done
cp /bin/dash "$root/bin/sh"

# Every library the binaries and the shell link, with the dynamic loader.
multiarch=$(gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)
libs=$( { for f in "$root"/usr/local/bin/* "$root/bin/sh"; do ldd "$f"; done
          ls /lib/"$multiarch"/libnss_{files,dns}.so.2 /lib/"$multiarch"/libresolv.so.2 2>/dev/null; } |
        awk '/=>/ {print $3; next} /^\// {print $1} /^\t\// {print $1}' | grep '^/' | sort -u)
for lib in $libs; do
  mkdir -p "$root$(dirname "$lib")"
  cp -L "$lib" "$root$lib"
done
# The loader is found by its absolute path; /lib64 must hold it too.
loader=$(ldd "$root/usr/local/bin/mhm_manager" | awk '/ld-linux/ {print $1}')
mkdir -p "$root$(dirname "$loader")"
cp -L "$loader" "$root$loader"

# Minimal /etc: users for tools, name resolution through files then DNS.
printf 'root:x:0:0:root:/root:/bin/sh\nnobody:x:65534:65534:nobody:/:/bin/sh\n' > "$root/etc/passwd"
printf 'root:x:0:\nnogroup:x:65534:\n' > "$root/etc/group"
printf 'hosts: files dns\n' > "$root/etc/nsswitch.conf"

cp launch/plant*.yaml "$root/opt/mhm/"
cp sim/workloads/*.yaml "$root/opt/mhm/workloads/"

tar -C "$root" -c . | docker import \
  -c 'ENV PATH=/usr/local/bin:/bin' \
  -c 'WORKDIR /data' \
  -m "mhm binaries from $build" - "$tag" >/dev/null
echo "build-image: $tag ($(du -sh "$root" | cut -f1) root filesystem)"
