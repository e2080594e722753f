#!/bin/sh
# Fetch Debian's source package of the installed LAMMPS into DEST and unpack it.
# A private apt configuration is used: its deb-src entries mirror the system's
# Debian deb entries (same mirror, suites, components), so the system's apt
# sources and lists are left untouched.
# usage: fetch-lammps-source.sh DEST [VERSION]
set -eu
dest=$1
ver=${2:-$(dpkg-query -W -f='${source:Version}' liblammps-dev 2>/dev/null || true)}
[ -n "$ver" ] || { echo "fetch-lammps-source: liblammps-dev is not installed and no version given" >&2; exit 1; }
# binNMU suffix (+bN) is not part of the source version
srcver=$(echo "$ver" | sed 's/+b[0-9]*$//')
upver=$(echo "$srcver" | sed 's/^[0-9]*://; s/-[^-]*$//')

mkdir -p "$dest"
if [ -f "$dest/.unpacked-$srcver" ]; then exit 0; fi

cfg="$dest/apt"
mkdir -p "$cfg/lists/partial" "$cfg/cache/archives/partial" "$cfg/parts" "$cfg/prefs"
codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
: > "$cfg/sources.list"
# one-line format
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
  [ -f "$f" ] || continue
  sed -n 's/^[[:space:]]*deb[[:space:]]\+\(\[[^]]*\][[:space:]]\+\)\?\([^[:space:]]\+\)[[:space:]]\+\([^[:space:]]\+\)[[:space:]]\+\(.*\)$/\2 \3 \4/p' "$f" |
  while read -r uri suite comps; do
    case "$suite" in "$codename"|"$codename"-updates|"$codename"-security|"$codename"/updates)
      echo "deb-src $uri $suite $comps" >> "$cfg/sources.list";; esac
  done
done
# deb822 format
for f in /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] || continue
  awk -v cn="$codename" '
    function flush() {
      if (types ~ /(^| )deb( |$)/ && uris != "" && suites != "") {
        n = split(uris, U, " "); m = split(suites, S, " ")
        for (i = 1; i <= n; i++) for (k = 1; k <= m; k++)
          if (S[k] == cn || S[k] == cn "-updates" || S[k] == cn "-security")
            print "deb-src " U[i] " " S[k] " " comps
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
apt-get -q $aptopts source --download-only "lammps=$srcver" >"$cfg/source.log" 2>&1 || { cat "$cfg/source.log" >&2; exit 1; }
orig=$(ls "$dest"/lammps_*.orig.tar.* | head -n 1)
rm -rf "$dest/lammps"
mkdir "$dest/lammps"
tar xf "$orig" -C "$dest/lammps" --strip-components=1
touch "$dest/.unpacked-$srcver"
echo "fetch-lammps-source: unpacked $(basename "$orig") (upstream $upver) into $dest/lammps"
