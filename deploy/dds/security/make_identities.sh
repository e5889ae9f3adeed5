#!/usr/bin/env bash
# Makes the DDS Security files of a cell with openssl (docs/operations.md, "DDS Security"):
# a CA, then for each identity an ECDSA P-256 key and certificate signed by the CA and its
# permissions signed by the CA, and the governance (governance.xml beside this script) signed
# by the CA.
#
#   make_identities.sh [--days N] OUT_DIR [IDENTITY...]
#       --days    validity of the certificates and permissions (default 730)
#       IDENTITY  pilesafed, arm, operator, driver_kinect, driver_sr4000, driver_fotonic,
#                 driver_sick_lms200 (default: all of them)
#
# OUT_DIR keeps ca.pem and ca_key.pem. A second run reuses that CA and remakes the identities
# it names. Then OUT_DIR holds:
#   ca.pem, ca_key.pem         the CA; its key signs everything and never goes to a cell
#   governance.p7s             the signed governance
#   ID.pem, ID_key.pem         the identity's certificate and private key
#   permissions_ID.p7s         what the identity may publish and subscribe to, signed
# A process with `"dds": {"security": {"dir": OUT_DIR, "identity": ID}}` in its config needs
# ca.pem, governance.p7s, ID.pem, ID_key.pem and permissions_ID.p7s.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
days=730
while [[ "${1:-}" == --* ]]; do
  case "$1" in
    --days) days="$2"; shift 2 ;;
    --help) sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make_identities.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
(($#)) || { sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
out="$1"
shift
identities=("$@")
sensors=(kinect sr4000 fotonic sick_lms200)
((${#identities[@]})) || identities=(pilesafed arm operator "${sensors[@]/#/driver_}")
command -v openssl > /dev/null || { echo "make_identities.sh: openssl is not installed (apt-get install openssl)" >&2; exit 2; }

# The topics each identity may publish and subscribe to (patterns as fnmatch; docs/interfaces.md).
publishes() {
  case "$1" in
    pilesafed) echo "rt/pilesafe/objects/* rt/pilesafe/support/graph rt/pilesafe/decision/candidates rt/pilesafe/decision/markers rt/pilesafe/health" ;;
    arm) echo "rt/pilesafe/cell/events" ;;
    operator) echo "rt/pilesafe/*" ;;
    driver_*) echo "rt/pilesafe/${1#driver_}/points rt/pilesafe/${1#driver_}/mounting rt/pilesafe/health" ;;
  esac
}
subscribes() {
  case "$1" in
    pilesafed) echo "rt/pilesafe/*/points rt/pilesafe/*/mounting rt/pilesafe/objects/* rt/pilesafe/support/graph rt/pilesafe/cell/events" ;;
    arm) echo "rt/pilesafe/decision/candidates rt/pilesafe/health" ;;
    operator) echo "rt/pilesafe/*" ;;
    driver_*) echo "" ;;
  esac
}
topics_xml() {
  local t
  for t in $1; do printf '            <topic>%s</topic>\n' "$t"; done
}

mkdir -p "$out"
cd "$out"
umask 077
if [[ ! -f ca.pem || ! -f ca_key.pem ]]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -days "$days" \
    -subj "/C=SE/O=pilesafe/CN=pilesafe cell CA" -keyout ca_key.pem -out ca.pem 2> /dev/null
  echo "[security] new CA: $out/ca.pem" >&2
fi
sign() { openssl smime -sign -in "$1" -text -out "$2" -signer ca.pem -inkey ca_key.pem; }
sign "$here/governance.xml" governance.p7s

not_before="$(date -u +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
for id in "${identities[@]}"; do
  case "$id" in
    pilesafed | arm | operator | driver_kinect | driver_sr4000 | driver_fotonic | driver_sick_lms200) ;;
    *) echo "make_identities.sh: unknown identity $id" >&2; exit 2 ;;
  esac
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -subj "/C=SE/O=pilesafe/CN=$id" \
    -keyout "${id}_key.pem" -out "$id.csr" 2> /dev/null
  openssl x509 -req -in "$id.csr" -CA ca.pem -CAkey ca_key.pem -CAcreateserial -sha256 -days "$days" \
    -out "$id.pem" 2> /dev/null
  rm -f "$id.csr"
  {
    cat << EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$id">
      <subject_name>CN=$id, O=pilesafe, C=SE</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>230</max></id_range>
        </domains>
EOF
    [[ -z "$(publishes "$id")" ]] || printf '        <publish>\n          <topics>\n%s\n          </topics>\n        </publish>\n' "$(topics_xml "$(publishes "$id")")"
    [[ -z "$(subscribes "$id")" ]] || printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n        </subscribe>\n' "$(topics_xml "$(subscribes "$id")")"
    cat << EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "permissions_$id.xml"
  sign "permissions_$id.xml" "permissions_$id.p7s"
  rm -f "permissions_$id.xml"
  echo "[security] $id: $out/$id.pem, permissions_$id.p7s" >&2
done
