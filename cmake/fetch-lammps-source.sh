#!/bin/sh
# Fetch Debian's source package of LAMMPS (default: the installed version) into DEST
# and unpack it. A private apt configuration is used: its deb-src entries mirror the
# system's Debian deb entries (same mirror, suites, components), so the system's apt
# sources and lists are left untouched. With SUITE (for example trixie, for LAMMPS
# 4 Feb 2025 = 20250204+dfsg.1-2 on a Debian 12 machine), the entries name that suite
# instead of the system's own; VERSION must then be given (apt would otherwise ask
# for the installed version).
# usage: fetch-lammps-source.sh DEST [VERSION [SUITE]]
set -eu
dest=$1
ver=${2:-$(dpkg-query -W -f='${source:Version}' liblammps-dev 2>/dev/null || true)}
suite=${3:-}
[ -n "$ver" ] || { echo "fetch-lammps-source: liblammps-dev is not installed and no version given" >&2; exit 1; }
# binNMU suffix (+bN) is not part of the source version
srcver=$(echo "$ver" | sed 's/+b[0-9]*$//')
upver=$(echo "$srcver" | sed 's/^[0-9]*://; s/-[^-]*$//')

mkdir -p "$dest"
if [ -f "$dest/.unpacked-$srcver" ]; then exit 0; fi

cfg="$dest/apt"
mkdir -p "$cfg/lists/partial" "$cfg/cache/archives/partial" "$cfg/parts" "$cfg/prefs"
codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
# the suite a system entry maps to: itself, or (with SUITE) SUITE for the main archive
# entry only (bookworm -> trixie; -updates and -security entries are dropped)
suite_for() {
  if [ -z "$suite" ]; then echo "$1"; elif [ "$1" = "$codename" ]; then echo "$suite"; else echo ""; fi
}
: > "$cfg/sources.list"
# one-line format
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
  [ -f "$f" ] || continue
  sed -n 's/^[[:space:]]*deb[[:space:]]\+\(\[[^]]*\][[:space:]]\+\)\?\([^[:space:]]\+\)[[:space:]]\+\([^[:space:]]\+\)[[:space:]]\+\(.*\)$/\2 \3 \4/p' "$f" |
  while read -r uri s comps; do
    case "$s" in "$codename"|"$codename"-updates|"$codename"-security|"$codename"/updates)
      t=$(suite_for "$s"); [ -z "$t" ] || echo "deb-src $uri $t $comps" >> "$cfg/sources.list";; esac
  done
done
# deb822 format
for f in /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] || continue
  awk -v cn="$codename" -v alt="$suite" '
    function flush() {
      if (types ~ /(^| )deb( |$)/ && uris != "" && suites != "") {
        n = split(uris, U, " "); m = split(suites, S, " ")
        for (i = 1; i <= n; i++) for (k = 1; k <= m; k++)
          if (S[k] == cn || S[k] == cn "-updates" || S[k] == cn "-security") {
            t = S[k]
            if (alt != "") t = (S[k] == cn) ? alt : ""
            if (t != "") print "deb-src " U[i] " " t " " comps
          }
      }
      types = uris = suites = comps = ""
    }
    /^[[:space:]]*$/ { flush(); next }
    /^[[:space:]]*#/ { next }
    { key = $1; sub(/:$/, "", key); $1 = ""; sub(/^ /, "");
      if (key == "Types") types = $0; else if (key == "URIs") uris = $0;
      else if (key == "Suites") suites = $0; else if (key == "Components") comps = $0 }
    END { flush() }' "$f" >> "$cfg/sources.list"
done
[ -s "$cfg/sources.list" ] || { echo "fetch-lammps-source: no Debian '$codename' apt source found to derive deb-src entries from" >&2; exit 1; }

aptopts="-o Dir::Etc::SourceList=$cfg/sources.list -o Dir::Etc::SourceParts=$cfg/parts \
 -o Dir::Etc::Preferences=$cfg/prefs/none -o Dir::Etc::PreferencesParts=$cfg/prefs \
 -o Dir::State::Lists=$cfg/lists -o Dir::Cache=$cfg/cache -o APT::Sandbox::User=root \
 -o Debug::NoLocking=1"
echo "fetch-lammps-source: fetching Debian source of lammps $srcver"
# shellcheck disable=SC2086
apt-get -q $aptopts update >"$cfg/update.log" 2>&1 || { cat "$cfg/update.log" >&2; exit 1; }
cd "$dest"
# shellcheck disable=SC2086
# (a mirror may not serve the .dsc of another suite: the upstream tarball is enough)
apt-get -q $aptopts source --download-only "lammps=$srcver" >"$cfg/source.log" 2>&1 ||
  ls "$dest"/lammps_*.orig.tar.* >/dev/null 2>&1 || { cat "$cfg/source.log" >&2; exit 1; }
orig=$(ls "$dest"/lammps_*.orig.tar.* | head -n 1)
rm -rf "$dest/lammps"
mkdir "$dest/lammps"
tar xf "$orig" -C "$dest/lammps" --strip-components=1
touch "$dest/.unpacked-$srcver"
echo "fetch-lammps-source: unpacked $(basename "$orig") (upstream $upver) into $dest/lammps"
