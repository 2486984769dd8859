#!/usr/bin/env bash
# Prepares everything the QEMU guest needs, idempotently, and caches it:
#   host packages (apt), Debian's 6.1 kernel .deb (downloaded once, unpacked, not
#   installed), modules.dep, and the initramfs. Safe to run concurrently (flock).
# Prints the cache directory's paths as shell assignments on stdout's last lines
# when called with --print-env (run.sh uses that).
#   VM_CACHE  cache directory (default /var/cache/seamtrack-vm as root, else ~/.cache/seamtrack-vm)
#   KPKG      kernel package (default: what linux-image-amd64 depends on, else the cached one)
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
if [ "$(id -u)" -eq 0 ]; then VM_CACHE=${VM_CACHE:-/var/cache/seamtrack-vm}
else VM_CACHE=${VM_CACHE:-$HOME/.cache/seamtrack-vm}; fi
mkdir -p "$VM_CACHE"
say() { echo "vm-setup: $*" >&2; }

exec 9>"$VM_CACHE/.lock"
flock 9

# 1. Host packages. The guest runs the host's own binaries (v4l2-ctl, ip, candump) in a chroot.
PACKAGES=(qemu-system-x86 busybox-static kmod cpio v4l-utils can-utils iproute2 coreutils)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then say "missing packages ${missing[*]}; run as root"; exit 1; fi
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# 2. Kernel .deb: downloaded once into the cache, unpacked (installing it would pull in
#    udev and initramfs-tools and write 400 MB into /boot and /lib/modules).
if [ -z "${KPKG:-}" ]; then
  KPKG=$(apt-cache depends linux-image-amd64 2>/dev/null \
         | awk '/Depends: linux-image-[0-9]/{print $2; exit}' || true)
fi
if [ -z "${KPKG:-}" ]; then
  # apt lists unavailable: fall back to a kernel already in the cache.
  KPKG=$(cd "$VM_CACHE" && ls -d kroot-* 2>/dev/null | sed 's/^kroot-//' | sort -V | tail -1 || true)
  [ -n "$KPKG" ] || { say "cannot find the kernel package (apt-cache depends linux-image-amd64)"; exit 1; }
  KPKG=linux-image-$KPKG
fi
KVER=${KPKG#linux-image-}
KROOT=$VM_CACHE/kroot-$KVER
if [ ! -f "$KROOT/lib/modules/$KVER/modules.dep" ]; then
  deb=$(ls "$VM_CACHE/$KPKG"_*.deb 2>/dev/null | head -1 || true)
  if [ -z "$deb" ]; then
    say "downloading $KPKG"
    # apt-get download as root warns about the unsandboxed _apt user; harmless.
    (cd "$VM_CACHE" && apt-get download -q "$KPKG" >&2 2>/dev/null) \
      || (cd "$VM_CACHE" && apt-get download "$KPKG" >&2)
    deb=$(ls "$VM_CACHE/$KPKG"_*.deb | head -1)
  fi
  say "unpacking $(basename "$deb")"
  rm -rf "$KROOT.tmp"
  dpkg-deb -x "$deb" "$KROOT.tmp"
  # The .deb ships no modules.dep (its postinst makes it).
  depmod -b "$KROOT.tmp" "$KVER"
  rm -rf "$KROOT"; mv "$KROOT.tmp" "$KROOT"
fi
[ -f "$KROOT/boot/vmlinuz-$KVER" ] || { say "no kernel image in $KROOT"; exit 1; }

# 3. Initramfs, rebuilt when the builder or /init change.
stamp=$(cat "$HERE/build-initramfs.sh" "$HERE/init" | sha256sum | cut -c1-12)
INITRD=$VM_CACHE/initramfs-$KVER-$stamp.cpio.gz
if [ ! -f "$INITRD" ]; then
  bash "$HERE/build-initramfs.sh" "$KROOT" "$KVER" "$INITRD.tmp" >&2
  mv "$INITRD.tmp" "$INITRD"
fi

if [ "${1:-}" = --print-env ]; then
  echo "VM_KERNEL=$KROOT/boot/vmlinuz-$KVER"
  echo "VM_INITRD=$INITRD"
  echo "VM_KVER=$KVER"
fi
