#!/usr/bin/env bash
# Builds the guest's initramfs: busybox-static, the kernel modules the guest tests
# need (with their dependencies), and /init.
# Usage: build-initramfs.sh <kroot> <kver> <out.cpio.gz>   (kroot: the unpacked linux-image .deb)
set -euo pipefail
KROOT=$1; KVER=$2; OUT=$3
HERE=$(cd "$(dirname "$0")" && pwd)
MODDIR=$KROOT/lib/modules/$KVER
[ -f "$MODDIR/modules.dep" ] || depmod -b "$KROOT" "$KVER"

# Top-level modules; dependencies come from modprobe --show-depends. Add a module
# here when a guest test needs one (only these are present in the guest).
MODS="virtio_pci 9pnet_virtio 9p overlay vivid vcan can_raw can_bcm can_gw can_isotp"

STAGE=$(mktemp -d "${TMPDIR:-/tmp}/seamtrack-initramfs.XXXXXX")
trap 'rm -rf "$STAGE"' EXIT
mkdir -p "$STAGE"/{bin,sbin,dev,proc,sys,tmp,run,host,newroot,lib/modules/"$KVER"}
[ -x /bin/busybox ] || { echo "build-initramfs: /bin/busybox missing (busybox-static)" >&2; exit 1; }
cp /bin/busybox "$STAGE/bin/busybox"

for m in $MODS; do
  modprobe -d "$KROOT" -S "$KVER" --show-depends "$m" | awk '$1=="insmod"{print $2}'
done | sort -u | while read -r ko; do
  rel=${ko#"$MODDIR"/}
  mkdir -p "$STAGE/lib/modules/$KVER/$(dirname "$rel")"
  cp "$ko" "$STAGE/lib/modules/$KVER/$rel"
done
cp "$MODDIR"/modules.{order,builtin,builtin.modinfo} "$STAGE/lib/modules/$KVER/"
depmod -b "$STAGE" "$KVER"   # so modprobe works in the guest

cp "$HERE/init" "$STAGE/init"; chmod 755 "$STAGE/init"
(cd "$STAGE" && find . -print0 | cpio --null -o -H newc --quiet) | gzip -1 > "$OUT"
echo "build-initramfs: $OUT ($(du -h "$OUT" | cut -f1)), $(find "$STAGE" -name '*.ko' | wc -l) modules"
