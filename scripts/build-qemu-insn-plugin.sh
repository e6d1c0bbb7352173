#!/usr/bin/env bash
# Builds QEMU's example TCG plugin tests/plugin/insn.c (counts executed guest instructions, a
# repeatable proxy for cycles) as build/qemu-plugins/libinsn.so. Debian ships no plugin binaries,
# but its qemu source package has the plugin API header and the example plugins.
# The source package must be that of the installed qemu-system-arm: QEMU refuses plugins built
# against another plugin API version. /etc/apt is left alone: a temporary apt configuration adds
# deb-src entries for the Debian archive the machine already uses.
# Needs: apt, dpkg-dev (dpkg-source), gcc, pkg-config, libglib2.0-dev. Skips if already built.
# usage: build-qemu-insn-plugin.sh [output-dir]
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out_dir=${1:-$root/build/qemu-plugins}
lib=$out_dir/libinsn.so
stamp=$out_dir/libinsn.so.qemu-version

# The source version the installed binary was built from (the binary's own may carry +bN).
version=$(dpkg-query -W -f='${source:Version}' qemu-system-arm)
if [ -f "$lib" ] && [ "$(cat "$stamp" 2>/dev/null)" = "$version" ]; then
  echo "build-qemu-insn-plugin: $lib is up to date (qemu $version)"
  exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/sources.d" "$work/lists/partial" "$work/cache" "$work/src"

# deb-src twins of the machine's Debian entries: suites named after this release
# (bookworm, bookworm-updates, bookworm-security), in one-line or deb822 format.
# shellcheck source=/dev/null
codename=$(. /etc/os-release && echo "${VERSION_CODENAME:?no VERSION_CODENAME in /etc/os-release}")
is_debian_suite() { [ "$1" = "$codename" ] || [[ "$1" == "$codename"-* ]]; }

for list in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
  [ -f "$list" ] || continue
  while read -r type rest; do
    [ "$type" = deb ] || continue
    # rest = [options] uri suite components...
    read -r -a words <<<"$rest"
    i=0
    if [[ "${words[0]}" == "["* ]]; then
      while [[ "${words[$i]}" != *"]" ]]; do i=$((i + 1)); done
      i=$((i + 1))
    fi
    if is_debian_suite "${words[$((i + 1))]}"; then echo "deb-src $rest"; fi
  done <"$list"
done >"$work/sources.d/debian-src.list"

for sources in /etc/apt/sources.list.d/*.sources; do
  [ -f "$sources" ] || continue
  # Per stanza: keep enabled "deb" stanzas, rewrite Types, keep only this release's suites.
  awk -v codename="$codename" '
    function flush() {
      if (stanza != "" && types ~ /(^|[ \t])deb([ \t]|$)/ && enabled !~ /^[ \t]*no/ && suites != "")
        printf "Types: deb-src\nSuites:%s\n%s\n", suites, stanza
      stanza = ""; types = ""; suites = ""; enabled = ""; field = ""
    }
    /^[ \t]*#/ { next }
    /^[ \t]*$/ { flush(); next }
    /^[^ \t]/ {
      field = tolower(substr($0, 1, index($0, ":") - 1)); value = substr($0, index($0, ":") + 1)
      if (field == "types") { types = value; next }
      if (field == "enabled") { enabled = value; next }
      if (field == "suites") {
        n = split(value, s, /[ \t]+/)
        for (i = 1; i <= n; i++) if (s[i] == codename || index(s[i], codename "-") == 1) suites = suites " " s[i]
        next
      }
    }
    /^[ \t]/ && (field == "types" || field == "suites" || field == "enabled") { next }
    { stanza = stanza $0 "\n" }
    END { flush() }
  ' "$sources"
done >"$work/sources.d/debian-src.sources"

if ! grep -q . "$work/sources.d/debian-src.list" "$work/sources.d/debian-src.sources"; then
  echo "build-qemu-insn-plugin: no Debian '$codename' entry found in /etc/apt" >&2
  exit 1
fi

apt_opts=(
  -o Dir::Etc::SourceList=/dev/null
  -o Dir::Etc::SourceParts="$work/sources.d"
  -o Dir::State::Lists="$work/lists"
  -o Dir::Cache="$work/cache"
  -o APT::Sandbox::User="$(id -un)"
  -o Debug::NoLocking=true
)
echo "build-qemu-insn-plugin: fetching the source of qemu $version"
apt-get "${apt_opts[@]}" -qq update
(cd "$work/src" && apt-get "${apt_opts[@]}" -q source --download-only "qemu=$version")

dsc=$(ls "$work"/src/qemu_*.dsc)
dsc_version=$(sed -n 's/^Version: //p' "$dsc")
if [ "$dsc_version" != "$version" ]; then
  echo "build-qemu-insn-plugin: got source $dsc_version, installed qemu-system-arm is from $version" >&2
  exit 1
fi
# apt has checked the files against the archive's signed index; dpkg-source's own signature
# check of the .dsc only warns (no Debian developer keys here), so its chatter goes to a log.
if ! dpkg-source --no-copy -x "$dsc" "$work/src/qemu" >"$work/dpkg-source.log" 2>&1; then
  cat "$work/dpkg-source.log" >&2
  exit 1
fi
src=$work/src/qemu

# The upstream version inside the source must be what the binary reports.
upstream=$(cat "$src/VERSION")
installed=$(qemu-system-arm --version | sed -n 's/^QEMU emulator version \([0-9.]*\).*/\1/p')
if [ "$upstream" != "$installed" ]; then
  echo "build-qemu-insn-plugin: source is QEMU $upstream, qemu-system-arm is $installed" >&2
  exit 1
fi

mkdir -p "$out_dir"
# shellcheck disable=SC2046  # pkg-config prints several words on purpose
gcc -O2 -shared -fPIC -I"$src/include/qemu" $(pkg-config --cflags glib-2.0) \
  "$src/tests/plugin/insn.c" -o "$lib.tmp" $(pkg-config --libs glib-2.0)
mv "$lib.tmp" "$lib"
echo "$version" >"$stamp"
echo "build-qemu-insn-plugin: built $lib from qemu $version (QEMU $upstream)"
