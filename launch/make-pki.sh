#!/usr/bin/env bash
# The DDS Security files of a plant (docs/DEPLOY.md, "Identities"):
#
#   launch/make-pki.sh PLANT_FILE DIR [--bin-dir build/bin] [--new-ca]
#
# DIR/ca.pem, ca.key     the plant's certificate authority (ECDSA P-256), kept
#                        when it exists unless --new-ca; ca.key signs, keep it
#                        off the plant's hosts
# DIR/governance.p7s     signed: only authenticated participants join;
#                        discovery, liveliness, RTPS messages and data encrypted
# DIR/NAME/cert.pem, key.pem, permissions.p7s
#                        one identity per process: manager, each agent by name
#                        (linear_element/0 ...), kiosk, operator, viewer; the
#                        permissions are least privilege, from the plant file
#                        (mhm_launch --pki-documents writes them unsigned)
#
# Run it again to rotate: every identity gets a new key and certificate from
# the same CA, and its permissions are signed again (a larger plant file gets
# the new agents' too); processes take them at their next start.
set -euo pipefail

usage() { echo "usage: $0 PLANT_FILE DIR [--bin-dir DIR] [--new-ca]" >&2; exit 2; }
[ $# -ge 2 ] || usage
plant=$1 dir=$2
shift 2
bin_dir="$(cd "$(dirname "$0")/.." && pwd)/build/bin"
new_ca=0
while [ $# -gt 0 ]; do
  case $1 in
    --bin-dir) bin_dir=$2; shift 2 ;;
    --new-ca) new_ca=1; shift ;;
    *) usage ;;
  esac
done
[ -r "$plant" ] || { echo "make-pki: cannot read the plant file $plant" >&2; exit 2; }
[ -x "$bin_dir/mhm_launch" ] || { echo "make-pki: no $bin_dir/mhm_launch (build first, or --bin-dir)" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make-pki: openssl is not installed (Debian: openssl)" >&2; exit 2; }

mkdir -p "$dir"
umask 077  # keys readable by their owner only
"$bin_dir/mhm_launch" "$plant" --pki-documents "$dir"

# Before 2038: Fast DDS 2.9 reads certificate dates into a 32-bit time.
days=$(( ( $(date -u -d 2037-12-31 +%s) - $(date -u +%s) ) / 86400 ))
if [ $new_ca -eq 1 ] || [ ! -s "$dir/ca.pem" ] || [ ! -s "$dir/ca.key" ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key"
  openssl req -new -x509 -key "$dir/ca.key" -out "$dir/ca.pem" -days "$days" -sha256 \
    -subj "/O=mhm/CN=mhm plant CA" 2>/dev/null
fi

sign() {  # XML -> signed S/MIME, as the Access-Permissions plugin reads it
  openssl smime -sign -in "$1" -text -out "$2" -signer "$dir/ca.pem" -inkey "$dir/ca.key" -md sha256
}
sign "$dir/governance.xml" "$dir/governance.p7s"

serial=$(date +%s)
while read -r name _subject; do
  own="$dir/$name"
  openssl ecparam -name prime256v1 -genkey -noout -out "$own/key.pem.new"
  # The subject is the permissions' subject_name (CN=NAME,O=mhm); a '/' in
  # a name is escaped for -subj.
  openssl req -new -key "$own/key.pem.new" -out "$own/cert.csr" -subj "/O=mhm/CN=${name//\//\\/}" 2>/dev/null
  serial=$((serial + 1))
  openssl x509 -req -in "$own/cert.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" -set_serial "$serial" \
    -days "$days" -sha256 -out "$own/cert.pem.new" 2>/dev/null
  sign "$own/permissions.xml" "$own/permissions.p7s.new"
  # Replaced only once all three are made: a failure leaves the old set whole.
  mv "$own/key.pem.new" "$own/key.pem"
  mv "$own/cert.pem.new" "$own/cert.pem"
  mv "$own/permissions.p7s.new" "$own/permissions.p7s"
  rm -f "$own/cert.csr"
done < "$dir/identities.txt"
chmod 644 "$dir/ca.pem" "$dir/governance.p7s"
echo "make-pki: $(wc -l < "$dir/identities.txt") identities in $dir (CA $dir/ca.pem)"
