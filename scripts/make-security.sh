#!/usr/bin/env bash
# make-security.sh OUT [DAYS]: a test PKI and the DDS-Security enclaves of dockplan, laid out as a
# ROS 2 SROS2 keystore (docs/security.md):
#   OUT/public/{ca,identity_ca,permissions_ca}.cert.pem
#   OUT/private/ca.key.pem                  (the CA key: never deploy it)
#   OUT/enclaves/governance.{xml,p7s}
#   OUT/enclaves/<enclave>/{identity_ca.cert.pem,cert.pem,key.pem,permissions_ca.cert.pem,
#                           governance.p7s,permissions.xml,permissions.p7s}
# Enclaves: planner, bridge, operator, vehicle. One CA serves as identity and permissions CA (as
# `ros2 security create_keystore` does). Certificates and grants are valid from one hour ago for
# DAYS days [365]; the stations' clocks must be right (Fast DDS checks validity on the wall clock).
# Needs openssl only. For a real deployment make the CA on an offline machine and keep
# OUT/private there.
set -euo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 OUT [DAYS]" >&2
  exit 2
fi
out="$1"
days="${2:-365}"
if ! [[ "$days" =~ ^[0-9]+$ ]] || [ "$days" -lt 1 ]; then
  echo "make-security.sh: DAYS = '$days': must be a whole number of days >= 1" >&2
  exit 2
fi
command -v openssl >/dev/null || { echo "make-security.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }
if [ -e "$out/enclaves" ]; then
  echo "make-security.sh: OUT = '$out' already holds enclaves; choose an empty folder" >&2
  exit 1
fi
umask 077
mkdir -p "$out/public" "$out/private" "$out/enclaves"
out="$(cd "$out" && pwd)"
ca_dir="$out/private/ca"
mkdir -p "$ca_dir/newcerts"
: >"$ca_dir/index.txt"
echo 1000 >"$ca_dir/serial"

# Validity: from one hour ago (clock skew between stations) for DAYS days.
not_before=$(date -u -d '-1 hour' +%Y%m%d%H%M%SZ)
not_after=$(date -u -d "+$days days" +%Y%m%d%H%M%SZ)
xml_not_before=$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)
xml_not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

openssl ecparam -name prime256v1 -out "$ca_dir/ec.param" 2>/dev/null

# --- the CA (identity and permissions) -------------------------------------------------------
openssl req -x509 -nodes -newkey "ec:$ca_dir/ec.param" -sha256 -days "$days" \
  -subj "/C=DE/O=dockplan test/CN=dockplan test CA" \
  -keyout "$out/private/ca.key.pem" -out "$out/public/ca.cert.pem" 2>/dev/null
cp "$out/public/ca.cert.pem" "$out/public/identity_ca.cert.pem"
cp "$out/public/ca.cert.pem" "$out/public/permissions_ca.cert.pem"

cat >"$ca_dir/ca.conf" <<EOF
[ ca ]
default_ca = dockplan_ca
[ dockplan_ca ]
dir = $ca_dir
database = \$dir/index.txt
new_certs_dir = \$dir/newcerts
serial = \$dir/serial
certificate = $out/public/ca.cert.pem
private_key = $out/private/ca.key.pem
default_md = sha256
policy = any_policy
unique_subject = no
copy_extensions = none
[ any_policy ]
countryName = optional
organizationName = optional
commonName = supplied
[ identity ]
basicConstraints = CA:FALSE
keyUsage = digitalSignature, keyAgreement
EOF

sign() {  # sign FILE.xml FILE.p7s: S/MIME signed by the permissions CA, as Fast DDS reads it
  openssl smime -sign -in "$1" -text -out "$2" -signer "$out/public/permissions_ca.cert.pem" \
    -inkey "$out/private/ca.key.pem"
}

# --- governance: who may join, what is protected ---------------------------------------------
# Unauthenticated participants are refused; discovery and liveliness are encrypted; every
# dockplan topic is access-controlled and its data encrypted. The submessages (sequence numbers,
# heartbeats, acknowledgements) of setpoints, commands, states and status are signed as well; those
# of the plan service are not: each signature is one more AES-GCM operation per message and per
# receiver, and on Debian 12's OpenSSL 3.0 every such operation looks its cipher up under a global
# lock, which made a secured plan round trip cost 3 times a plain one under load. An unsigned
# submessage can be forged by a participant inside the domain to delay a plan reply (a false
# heartbeat or gap), not to change it: the reply itself stays encrypted and authenticated.
# topic_rule EXPRESSION METADATA: a topic rule; every topic is access-controlled, discovered and
# kept alive under protection, and its data encrypted; METADATA is its submessages' protection.
topic_rule() {
  cat <<RULE
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
RULE
}
cat >"$out/enclaves/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
$(topic_rule 'r[qr]/dockplan/plan*' NONE)
$(topic_rule '*' SIGN)
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$out/enclaves/governance.xml" "$out/enclaves/governance.p7s"

# --- the enclaves ------------------------------------------------------------------------------
# topics NAME...: the <topics> element of a publish or subscribe rule.
topics() {
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
}

# enclave NAME "PUBLISH TOPICS" "SUBSCRIBE TOPICS"
enclave() {
  local name="$1" publish="$2" subscribe="$3" dir="$out/enclaves/$1"
  mkdir -p "$dir"
  openssl req -new -nodes -newkey "ec:$ca_dir/ec.param" -sha256 \
    -subj "/C=DE/O=dockplan test/CN=dockplan $name" \
    -keyout "$dir/key.pem" -out "$ca_dir/$name.csr" 2>/dev/null
  openssl ca -batch -config "$ca_dir/ca.conf" -extensions identity -startdate "$not_before" \
    -enddate "$not_after" -in "$ca_dir/$name.csr" -out "$dir/cert.pem" -notext 2>/dev/null
  cp "$out/public/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
  cp "$out/public/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
  cp "$out/enclaves/governance.p7s" "$dir/governance.p7s"
  # The grant's subject in exactly the order Fast DDS compares it (RFC 2253).
  local subject
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="dockplan_$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$xml_not_before</not_before><not_after>$xml_not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
EOF
    # shellcheck disable=SC2086
    topics $publish
    cat <<EOF
        </publish>
        <subscribe>
EOF
    # shellcheck disable=SC2086
    topics $subscribe
    cat <<EOF
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
}

# The planner: the docking service (serve), the controller's setpoints and status, the replies.
enclave planner \
  "rt/dockplan/joint_setpoint rt/dockplan/docking_status rr/dockplan/planReply rr/dockplan/commandReply" \
  "rt/dockplan/auv_state rq/dockplan/planRequest rq/dockplan/commandRequest rt/dockplan/joint_states"
# The hardware bridge: joint (and gantry) states out, setpoints in.
enclave bridge \
  "rt/dockplan/joint_states rt/dockplan/gantry_state" \
  "rt/dockplan/joint_setpoint rt/dockplan/gantry_setpoint"
# An operator: plan and command requests out; their replies and the docking status in.
enclave operator \
  "rq/dockplan/planRequest rq/dockplan/commandRequest" \
  "rr/dockplan/planReply rr/dockplan/commandReply rt/dockplan/docking_status"
# The vehicle's navigation (or the lab's sensor and the gantry's scenario that moves the mock-up):
# AUV state out; the gantry's state in.
enclave vehicle \
  "rt/dockplan/auv_state rt/dockplan/gantry_setpoint" \
  "rt/dockplan/gantry_state rt/dockplan/docking_status"

rm -f "$ca_dir"/*.csr
echo "make-security.sh: CA and enclaves planner, bridge, operator, vehicle in $out/enclaves (valid $days days)"
