#!/usr/bin/env bash
# Makes the files DDS Security needs for the robot link (docs/dds.md,
# "Security"), for tests and for trying it out: a test CA, identities, a
# governance document and one permissions document per identity, all signed
# by the CA as the OMG DDS Security spec requires (S/MIME, openssl smime -sign).
#
#   scripts/make-dds-security.sh DIR
#
# DIR/ca.cert.pem, ca.key.pem             the CA (identity CA and permissions CA)
# DIR/governance.xml, governance.p7s      discovery, liveliness, RTPS and every topic encrypted
# DIR/NAME.cert.pem, NAME.key.pem         identity certificate and private key, for NAME in
#                                         host, world, tool, operator
# DIR/NAME.permissions.xml, .p7s          what NAME may publish and subscribe:
#   host   publishes commands (*/*/command) and cgda/* (progress, summary, model, features)
#   world  publishes joint states, wrenches, camera images and its drawable state
#          (*/*/state, */*/wrench, */*/rgb, */world)
#   tool   publishes nothing; host, world and tool may subscribe to every topic
#   operator  publishes the e-stop (*/estop, cgda-estop --identity operator) and
#          subscribes to nothing: it can stop the arm, never move it or read it
# DIR/rogue/...                           a participant with the host's permissions whose CA
#                                         nobody trusts (the tests' intruder)
#
# Idempotent: files already there are kept (delete DIR to make new ones), an
# incomplete set is completed. Keys are ECDSA P-256, unencrypted (test keys:
# keep DIR private, 0700). The certificates are valid for 10 years.
set -euo pipefail
set -f  # no globbing: topic expressions such as */*/command are text

die() { echo "make-dds-security.sh: $*" >&2; exit 1; }

[ $# -eq 1 ] || die "usage: scripts/make-dds-security.sh DIR (one argument: the folder to write)"
command -v openssl >/dev/null || die "openssl not found (Debian: apt-get install openssl; scripts/install-deps.sh installs it)"
dir=$1
[ -n "$dir" ] || die "DIR is empty"
if [ -e "$dir" ] && [ ! -d "$dir" ]; then die "'$dir' exists and is not a folder"; fi
mkdir -p "$dir" || die "cannot create folder '$dir'"
[ -w "$dir" ] || die "folder '$dir' is not writable"
chmod 700 "$dir"
dir=$(cd "$dir" && pwd)

# The DDS domains the documents cover: every domain cgda accepts.
domain_min=0
domain_max=232
# Permissions validity (the parser wants YYYY-MM-DDTHH:MM:SS).
not_before=$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')
not_after=$(date -u +%Y-%m-%dT%H:%M:%S -d '+3650 days')

log=$(mktemp)
trap 'rm -f "$log"' EXIT
# Runs openssl quietly; on failure prints what it said and stops.
ossl() { openssl "$@" >"$log" 2>&1 || { cat "$log" >&2; die "openssl $1 failed (for $target)"; }; }

# Writes $2 through a temporary file so that an interrupted run never leaves a
# half-written file where a complete one is expected.
publish() { mv -f "$1" "$2"; }

# make_ca SUBDIR NAME: DIR/SUBDIR/ca.{key,cert}.pem
make_ca() {
  local at=$1 name=$2
  target=$at/ca.cert.pem
  [ -s "$at/ca.cert.pem" ] && [ -s "$at/ca.key.pem" ] && return 0
  ossl ecparam -name prime256v1 -genkey -noout -out "$at/ca.key.pem.tmp"
  ossl req -new -x509 -sha256 -days 3650 -key "$at/ca.key.pem.tmp" -out "$at/ca.cert.pem.tmp" \
    -subj "/O=cgda/CN=$name" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
  chmod 600 "$at/ca.key.pem.tmp"
  publish "$at/ca.key.pem.tmp" "$at/ca.key.pem"
  publish "$at/ca.cert.pem.tmp" "$at/ca.cert.pem"
}

# sign_smime SUBDIR FILE.xml: FILE.p7s, the document signed by SUBDIR's CA.
sign_smime() {
  local at=$1 xml=$2
  local p7s=${xml%.xml}.p7s
  target=$p7s
  if [ -s "$p7s" ] && [ "$p7s" -nt "$xml" ] && [ "$p7s" -nt "$at/ca.cert.pem" ]; then return 0; fi
  ossl smime -sign -text -in "$xml" -out "$p7s.tmp" -signer "$at/ca.cert.pem" -inkey "$at/ca.key.pem"
  publish "$p7s.tmp" "$p7s"
}

# write_if_changed FILE: stdin to FILE, unless FILE already holds the same text.
write_if_changed() {
  local file=$1
  cat >"$file.tmp"
  if [ -f "$file" ] && cmp -s "$file.tmp" "$file"; then rm -f "$file.tmp"; else publish "$file.tmp" "$file"; fi
}

# make_identity SUBDIR NAME: SUBDIR/NAME.{key,cert}.pem signed by SUBDIR's CA.
make_identity() {
  local at=$1 name=$2
  target=$at/$name.cert.pem
  if [ -s "$at/$name.cert.pem" ] && [ -s "$at/$name.key.pem" ] && [ "$at/$name.cert.pem" -nt "$at/ca.cert.pem" ]; then
    return 0
  fi
  ossl ecparam -name prime256v1 -genkey -noout -out "$at/$name.key.pem.tmp"
  chmod 600 "$at/$name.key.pem.tmp"
  ossl req -new -sha256 -key "$at/$name.key.pem.tmp" -out "$at/$name.csr" -subj "/O=cgda/CN=$name"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$at/$name.ext"
  ossl x509 -req -sha256 -days 3650 -in "$at/$name.csr" -CA "$at/ca.cert.pem" -CAkey "$at/ca.key.pem" \
    -CAcreateserial -extfile "$at/$name.ext" -out "$at/$name.cert.pem.tmp"
  rm -f "$at/$name.csr" "$at/$name.ext"
  publish "$at/$name.key.pem.tmp" "$at/$name.key.pem"
  publish "$at/$name.cert.pem.tmp" "$at/$name.cert.pem"
}

# The governance: a protected domain (no unauthenticated participant;
# discovery, liveliness and every RTPS message encrypted), every topic with
# read and write access control and its data and metadata encrypted.
write_governance() {
  local at=$1
  write_if_changed "$at/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- cgda robot link: made by scripts/make-dds-security.sh -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# topics_xml TOPIC...: <topics> of a publish or subscribe rule.
topics_xml() {
  local t
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
}

# write_permissions SUBDIR NAME "PUBLISHED TOPICS" ["SUBSCRIBED TOPICS"]:
# what NAME may do: publish only the topics listed (none: no publish rule
# at all), subscribe to those of the fourth argument (default every topic;
# "": no subscribe rule). Anything else is denied.
write_permissions() {
  local at=$1 name=$2 published=$3 subscribed=${4-*}
  local subject
  # The subject as Fast DDS reads it from the certificate (RFC 2253).
  subject=$(openssl x509 -in "$at/$name.cert.pem" -noout -subject -nameopt RFC2253) \
    || die "cannot read the subject of $at/$name.cert.pem"
  subject=${subject#subject=}
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- cgda robot link, identity '$name': made by scripts/make-dds-security.sh -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="cgda_$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
        </domains>
EOF
    if [ -n "$published" ]; then
      echo "        <publish>"
      # shellcheck disable=SC2086
      topics_xml $published
      echo "        </publish>"
    fi
    if [ -n "$subscribed" ]; then
      echo "        <subscribe>"
      # shellcheck disable=SC2086
      topics_xml $subscribed
      echo "        </subscribe>"
    fi
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$at/$name.permissions.xml.new"
  # The dates change every run: keep the old document when only they differ.
  if [ -f "$at/$name.permissions.xml" ] &&
    diff -q <(grep -v '<not_' "$at/$name.permissions.xml.new") <(grep -v '<not_' "$at/$name.permissions.xml") >/dev/null &&
    [ "$at/$name.permissions.xml" -nt "$at/$name.cert.pem" ]; then
    rm -f "$at/$name.permissions.xml.new"
  else
    publish "$at/$name.permissions.xml.new" "$at/$name.permissions.xml"
  fi
  sign_smime "$at" "$at/$name.permissions.xml"
}

host_topics='*/*/command */estop cgda/* rt/cgda/*'
world_topics='*/*/state */*/wrench */*/rgb */world'

make_ca "$dir" "cgda test CA"
write_governance "$dir"
sign_smime "$dir" "$dir/governance.xml"
make_identity "$dir" host
make_identity "$dir" world
make_identity "$dir" tool
make_identity "$dir" operator
write_permissions "$dir" host "$host_topics"
write_permissions "$dir" world "$world_topics"
write_permissions "$dir" tool ""
write_permissions "$dir" operator "*/estop" ""

# The intruder: a complete, self-consistent set from a CA of its own.
mkdir -p "$dir/rogue"
make_ca "$dir/rogue" "rogue CA"
write_governance "$dir/rogue"
sign_smime "$dir/rogue" "$dir/rogue/governance.xml"
make_identity "$dir/rogue" rogue
write_permissions "$dir/rogue" rogue "$host_topics"

# A last check that the trusted set verifies as Fast DDS will verify it.
for f in governance host.permissions world.permissions tool.permissions operator.permissions; do
  target=$dir/$f.p7s
  ossl smime -verify -in "$dir/$f.p7s" -CAfile "$dir/ca.cert.pem" -out /dev/null
done
for n in host world tool operator; do
  target=$dir/$n.cert.pem
  ossl verify -CAfile "$dir/ca.cert.pem" "$dir/$n.cert.pem"
done
rm -f "$dir/ca.cert.srl" "$dir/rogue/ca.cert.srl"
echo "make-dds-security.sh: DDS Security files in $dir (identities host, world, tool, operator; rogue/ untrusted)" >&2
