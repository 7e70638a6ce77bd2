#!/bin/sh
# Test certificates for the MQTT TLS test, made at test time and never committed:
#   make_test_certs.sh DIR  ->  DIR/ca.crt, DIR/server.crt, DIR/server.key (for 127.0.0.1, one day),
#                               DIR/other-ca.crt (a CA that did not sign the server's certificate)
set -eu
dir=$1
mkdir -p "$dir"
cd "$dir"
openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj "/CN=Dubravka test CA" -keyout ca.key -out ca.crt 2>/dev/null
openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj "/CN=Another CA" -keyout other-ca.key -out other-ca.crt 2>/dev/null
openssl req -newkey rsa:2048 -nodes -subj "/CN=127.0.0.1" -keyout server.key -out server.csr 2>/dev/null
printf 'subjectAltName=IP:127.0.0.1\n' > san.ext
openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 1 -extfile san.ext -out server.crt 2>/dev/null
chmod 600 ca.key other-ca.key server.key
