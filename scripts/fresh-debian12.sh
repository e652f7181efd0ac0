#!/usr/bin/env bash
# The README's test command on a fresh Debian 12: debootstraps a minbase
# bookworm root into DIR/root, clones the repository's committed HEAD into
# it, and runs `bash .ci/run` there (CI=true, a clean environment), so every
# package comes through scripts/setup.sh as on a new machine. Not a CI test:
# run it before a release, as root (debootstrap, chroot, mounts), under nice:
#
#   sudo nice -n 10 bash scripts/fresh-debian12.sh [DIR]    # DIR: /var/tmp/heed-fresh
#
# The root gets /proc, /sys and /dev (bind mounts, undone on any exit), this
# machine's resolv.conf, and this machine's own certificate authorities
# (/usr/local/share/ca-certificates, e.g. a network's TLS proxy), nothing else.
# DIR/run.log keeps the whole output; the exit status is .ci/run's.
#
# Environment: HEED_FRESH_MIRROR (Debian mirror, default http://deb.debian.org/debian),
# HEED_FRESH_CA_DIR (certificate authorities to add, default /usr/local/share/ca-certificates).
set -euo pipefail

repo="$(cd "$(dirname "$0")/.." && pwd -P)"
dir="${1:-/var/tmp/heed-fresh}"
mirror="${HEED_FRESH_MIRROR:-http://deb.debian.org/debian}"
ca_dir="${HEED_FRESH_CA_DIR:-/usr/local/share/ca-certificates}"

die() { echo "fresh-debian12: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, chroot and bind mounts): sudo bash $0 ${1:-}"
case "$dir" in
  /*) ;;
  *) die "DIR must be an absolute path, got '$dir'" ;;
esac
mkdir -p "$dir"
dir="$(cd "$dir" && pwd -P)"
case "$dir/" in
  "$repo"/*) die "DIR $dir is inside the repository $repo; give a folder outside it" ;;
esac
[ "$dir" != / ] || die "DIR must not be /"
head="$(git -c safe.directory="$repo" -C "$repo" rev-parse --verify HEAD)" || die "$repo is not a git repository with a commit"
if ! command -v debootstrap >/dev/null 2>&1; then
  echo "fresh-debian12: installing debootstrap"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap
fi

root="$dir/root"
log="$dir/run.log"

mounted=()
child=
cleanup() {
  local i
  # The run inside is its own process group (setsid below): stop all of it
  # before unmounting.
  if [ -n "$child" ] && kill -0 "$child" 2>/dev/null; then
    kill -TERM -- "-$child" 2>/dev/null || true
    sleep 5
    kill -KILL -- "-$child" 2>/dev/null || true
  fi
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount -R "${mounted[i]}" 2>/dev/null || umount -R -l "${mounted[i]}" ||
      echo "fresh-debian12: could not unmount ${mounted[i]}" >&2
  done
  mounted=()
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

# A fresh root each time; never remove one that still has something mounted.
if [ -e "$root" ]; then
  if findmnt -rn -o TARGET | awk -v r="$root" '$0 == r || index($0, r "/") == 1 { found = 1 } END { exit !found }'; then
    die "something is still mounted under $root (findmnt | grep $root); unmount it first"
  fi
  echo "fresh-debian12: removing the previous root $root"
  rm -rf --one-file-system "$root"
fi

exec > >(tee "$log") 2>&1
start=$(date +%s)
echo "fresh-debian12: $(date -u '+%F %T UTC'): Debian 12 minbase into $root from $mirror; repository $repo at $head"

debootstrap --variant=minbase bookworm "$root" "$mirror"

# The sources of a Debian 12 installed from the installer: the release,
# its updates and the security archive.
security="${mirror%/debian}/debian-security"
cat > "$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
EOF
# No daemon starts inside the root when its package is installed.
printf '#!/bin/sh\nexit 101\n' > "$root/usr/sbin/policy-rc.d"
chmod +x "$root/usr/sbin/policy-rc.d"
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
# This machine's own certificate authorities (as on any machine of its
# network); ca-certificates, once scripts/setup.sh installs it, keeps them.
mkdir -p "$root/usr/local/share/ca-certificates" "$root/etc/ssl/certs"
if compgen -G "$ca_dir/*.crt" >/dev/null; then
  cp "$ca_dir"/*.crt "$root/usr/local/share/ca-certificates/"
  cat "$ca_dir"/*.crt > "$root/etc/ssl/certs/ca-certificates.crt"
fi

for m in proc sys dev; do
  mount --rbind "/$m" "$root/$m"
  mounted+=("$root/$m")
  mount --make-rslave "$root/$m"
done

# The committed HEAD, not the working tree.
git -c safe.directory="$repo" clone -q --no-checkout "$repo" "$root/root/heed"
git -C "$root/root/heed" checkout -q --detach "$head"

echo "fresh-debian12: $(date -u '+%F %T UTC'): bash .ci/run in the root"
# In the background and waited for, so that a signal reaches the trap at
# once; setsid makes it a process group the trap can stop whole.
setsid chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  LANG=C.UTF-8 TERM=dumb CI=true /bin/bash -c 'cd /root/heed && bash .ci/run' </dev/null &
child=$!
rc=0
wait "$child" || rc=$?
child=
end=$(date +%s)
echo "fresh-debian12: $(date -u '+%F %T UTC'): .ci/run exited $rc after $(( (end - start) / 60 )) min $(( (end - start) % 60 )) s" \
     "(debootstrap, setup, build and tests); log $log"
exit $rc
