#!/usr/bin/env bash
# Makes DDS Security keystores for xhmap in the layout of ROS 2's sros2, so
# that a keystore made by `ros2 security create_keystore` works the same:
#
#   DIR/public/{identity_ca,permissions_ca}.cert.pem
#   DIR/private/{identity_ca,permissions_ca}.key.pem
#   DIR/enclaves/governance.{xml,p7s}
#   DIR/enclaves/<enclave>/{cert.pem,key.pem,permissions.{xml,p7s}}
#       and identity_ca.cert.pem, permissions_ca.cert.pem, governance.p7s
#       as links to the keystore's own
#
#   scripts/security.sh create-keystore DIR
#       an identity CA and a permissions CA (ECDSA P-256) and the governance
#       signed by the permissions CA: discovery and liveliness encrypted,
#       every topic's data and metadata encrypted with read and write access
#       control, unauthenticated participants refused
#   scripts/security.sh create-enclave DIR NAME [--publish TOPIC]...
#                       [--subscribe TOPIC]... [--valid-from TIME]
#                       [--valid-until TIME]
#       a private key and a certificate (CN=NAME) of the identity CA, and
#       permissions signed by the permissions CA for exactly the DDS topics
#       NAME publishes and subscribes: those of the xhmap enclaves below, or
#       those given (every enclave may publish ros_discovery_info, the ROS 2
#       graph). TIME is YYYYMMDDHHMMSSZ (UTC); the certificate is valid from
#       now for 10 years by default (the permissions always are).
#   scripts/security.sh demo DIR
#       create-keystore and the enclaves /xhmap/camera, /xhmap/tilt,
#       /xhmap/obstacles, /xhmap/viewer, /xhmap/listener, /xhmap/recorder and
#       /xhmap/foxglove
#
# Then: ROS_SECURITY_KEYSTORE=DIR ROS_SECURITY_ENABLE=true
# ROS_SECURITY_STRATEGY=Enforce (see README, Secure deployment).
# Exit: 0 done, 1 openssl failed, 2 bad arguments.
set -euo pipefail

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//' >&2
  exit 2
}

# Validity of the CAs and, by default, of the enclave certificates [days].
readonly VALID_DAYS=3650
readonly GRAPH_TOPIC=ros_discovery_info

# The DDS topics of the xhmap enclaves: "publish: ...; subscribe: ...".
enclave_topics() {
  case "$1" in
    /xhmap/camera)
      echo "rt/stereo/disparity rt/stereo/left/image_rect rt/tf_static rt/diagnostics;" ;;
    /xhmap/tilt) echo "rt/tilt/imu rt/tf_static rt/diagnostics;" ;;
    /xhmap/obstacles)
      echo "rt/obstacles/grid rt/obstacles/xhmap rt/obstacles/tracks rt/obstacles/disc_map" \
        "rt/diagnostics; rt/stereo/disparity rt/tilt/imu" ;;
    /xhmap/viewer)
      echo "; rt/obstacles/grid rt/obstacles/xhmap rt/obstacles/tracks rt/obstacles/disc_map" ;;
    /xhmap/listener) echo "; rt/obstacles/grid rt/obstacles/tracks rt/diagnostics rt/tilt/imu" ;;
    /xhmap/recorder)
      echo "; rt/stereo/disparity rt/stereo/left/image_rect rt/tilt/imu rt/obstacles/grid" \
        "rt/obstacles/xhmap rt/obstacles/tracks rt/diagnostics" ;;
    # xhmap-foxglove bridges any of the topics xhmap-record can record.
    /xhmap/foxglove)
      echo "; rt/stereo/disparity rt/stereo/left/image_rect rt/tilt/imu rt/obstacles/grid" \
        "rt/obstacles/xhmap rt/obstacles/tracks rt/diagnostics" ;;
    *) return 1 ;;
  esac
}

die() {
  echo "security.sh: $*" >&2
  exit 2
}

# openssl, its output shown only when it fails.
ossl() {
  local out
  if ! out="$(openssl "$@" 2>&1)"; then
    echo "security.sh: openssl $1 failed:" >&2
    echo "$out" >&2
    exit 1
  fi
}

# S/MIME signature of FILE.xml by the permissions CA into FILE.p7s, as
# sros2 writes it (detached, text).
sign() {
  local dir="$1" xml="$2"
  ossl smime -sign -text -in "$xml" -out "${xml%.xml}.p7s" \
    -signer "$dir/public/permissions_ca.cert.pem" -inkey "$dir/private/permissions_ca.key.pem"
}

new_key() {
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1"
  chmod 600 "$1"
}

new_ca() {
  local dir="$1" name="$2" work="$3"
  cat >"$work/$name.cnf" <<EOF
[req]
distinguished_name = dn
x509_extensions = ca
prompt = no
[dn]
CN = xhmap $name
[ca]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
EOF
  new_key "$dir/private/$name.key.pem"
  ossl req -x509 -new -config "$work/$name.cnf" -key "$dir/private/$name.key.pem" -sha256 \
    -days "$VALID_DAYS" -out "$dir/public/$name.cert.pem"
}

governance_xml() {
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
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

create_keystore() {
  local dir="$1"
  [ ! -e "$dir/public" ] || die "$dir already holds a keystore"
  mkdir -p "$dir/public" "$dir/private" "$dir/enclaves"
  chmod 700 "$dir/private"
  local work
  work="$(mktemp -d)"
  new_ca "$dir" identity_ca "$work"
  new_ca "$dir" permissions_ca "$work"
  rm -rf "$work"
  governance_xml >"$dir/enclaves/governance.xml"
  sign "$dir" "$dir/enclaves/governance.xml"
}

# <topics><topic>A</topic>...</topics> of the words in $1.
topics_xml() {
  local t
  echo "          <topics>"
  for t in $1; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
}

# ISO 8601 of a YYYYMMDDHHMMSSZ time, for the permissions' validity.
iso_time() {
  echo "${1:0:4}-${1:4:2}-${1:6:2}T${1:8:2}:${1:10:2}:${1:12:2}"
}

permissions_xml() {
  local name="$1" publish="$2" subscribe="$3" from="$4" until="$5"
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity>
        <not_before>$(iso_time "$from")</not_before>
        <not_after>$(iso_time "$until")</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
        <publish>
$(topics_xml "$GRAPH_TOPIC $publish")
        </publish>
EOF
  if [ -n "${subscribe// /}" ]; then
    echo "        <subscribe>"
    topics_xml "$subscribe"
    echo "        </subscribe>"
  fi
  cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# The certificate of enclave NAME in OUT, issued by the identity CA for the
# given validity (openssl ca: openssl x509 cannot set a start date).
issue_certificate() {
  local dir="$1" name="$2" key="$3" out="$4" from="$5" until="$6"
  local work
  work="$(mktemp -d)"
  touch "$work/index.txt"
  echo 01 >"$work/serial"
  cat >"$work/ca.cnf" <<EOF
[ca]
default_ca = identity
[identity]
database = $work/index.txt
new_certs_dir = $work
serial = $work/serial
default_md = sha256
policy = any
unique_subject = no
email_in_dn = no
x509_extensions = enclave
[any]
commonName = supplied
[enclave]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
[req]
distinguished_name = dn
prompt = no
utf8 = yes
[dn]
CN = $name
EOF
  ossl req -new -config "$work/ca.cnf" -key "$key" -out "$work/csr.pem"
  ossl ca -batch -notext -config "$work/ca.cnf" -cert "$dir/public/identity_ca.cert.pem" \
    -keyfile "$dir/private/identity_ca.key.pem" -in "$work/csr.pem" -out "$out" \
    -startdate "$from" -enddate "$until"
  rm -rf "$work"
}

create_enclave() {
  local dir="$1" name="$2"
  shift 2
  case "$name" in /*) ;; *) die "enclave '$name' is not absolute (e.g. /xhmap/camera)" ;; esac
  [ -f "$dir/public/identity_ca.cert.pem" ] || die "$dir is no keystore (create-keystore first)"
  local publish="" subscribe="" given=0
  local now later from until
  now="$(date -u +%Y%m%d%H%M%SZ)"
  later="$(date -u -d "+$VALID_DAYS days" +%Y%m%d%H%M%SZ)"
  from="$now" until="$later"
  while [ $# -gt 0 ]; do
    [ $# -ge 2 ] || usage
    case "$1" in
      --publish) publish+=" $2" given=1 ;;
      --subscribe) subscribe+=" $2" given=1 ;;
      --valid-from) from="$2" ;;
      --valid-until) until="$2" ;;
      *) usage ;;
    esac
    shift 2
  done
  for t in "$from" "$until"; do
    [[ "$t" =~ ^[0-9]{14}Z$ ]] || die "time '$t' is not YYYYMMDDHHMMSSZ"
  done
  if [ "$given" = 0 ]; then
    local topics
    topics="$(enclave_topics "$name")" ||
      die "no topics known for enclave '$name': give --publish and --subscribe"
    publish="${topics%%;*}"
    subscribe="${topics#*;}"
  fi
  local enclave="$dir/enclaves${name%/}"
  [ ! -e "$enclave/cert.pem" ] || die "enclave $name exists in $dir"
  mkdir -p "$enclave"
  new_key "$enclave/key.pem"
  issue_certificate "$dir" "$name" "$enclave/key.pem" "$enclave/cert.pem" "$from" "$until"
  # The grant's validity is the default whatever the certificate's.
  permissions_xml "$name" "$publish" "$subscribe" "$now" "$later" >"$enclave/permissions.xml"
  sign "$dir" "$enclave/permissions.xml"
  local up
  up="$(realpath --relative-to="$enclave" "$dir")"
  ln -sfn "$up/public/identity_ca.cert.pem" "$enclave/identity_ca.cert.pem"
  ln -sfn "$up/public/permissions_ca.cert.pem" "$enclave/permissions_ca.cert.pem"
  ln -sfn "$up/enclaves/governance.p7s" "$enclave/governance.p7s"
}

[ $# -ge 2 ] || usage
command -v openssl >/dev/null || die "openssl not found (scripts/setup.sh installs it)"
case "$1" in
  create-keystore)
    [ $# -eq 2 ] || usage
    create_keystore "$2"
    ;;
  create-enclave)
    [ $# -ge 3 ] || usage
    create_enclave "${@:2}"
    ;;
  demo)
    [ $# -eq 2 ] || usage
    create_keystore "$2"
    for name in /xhmap/camera /xhmap/tilt /xhmap/obstacles /xhmap/viewer /xhmap/listener \
      /xhmap/recorder /xhmap/foxglove; do
      create_enclave "$2" "$name"
    done
    ;;
  *) usage ;;
esac
