# tests/data/browser/serve.sh: sourced by the browser tests' cmd files.
#   serve_dir DIR     serves DIR with python3 -m http.server on 127.0.0.1 at a
#                     free port (the kernel picks it: port 0), sets $PORT and
#                     stops the server when the test's shell exits (trap).
# The server's log goes to $OUT/http.log.
serve_dir() {
  local dir="$1" i
  python3 -u -m http.server 0 --bind 127.0.0.1 --directory "$dir" > "$OUT/http.log" 2>&1 &
  SERVER_PID=$!
  trap 'kill "$SERVER_PID" 2> /dev/null || true; wait "$SERVER_PID" 2> /dev/null || true' EXIT
  PORT=
  for i in $(seq 100); do
    PORT=$(sed -n 's/^Serving HTTP on 127\.0\.0\.1 port \([0-9][0-9]*\).*/\1/p' "$OUT/http.log")
    [ -n "$PORT" ] && break
    kill -0 "$SERVER_PID" 2> /dev/null || break
    sleep 0.1
  done
  if [ -z "$PORT" ]; then
    echo "serve.sh: python3 -m http.server did not start on $dir:" >&2
    cat "$OUT/http.log" >&2
    return 1
  fi
}
