# The surfnav binary in a small image, for the array jobs of cluster/kubernetes and cluster/aws.
# Built from the repository's root (the workspace), with cluster/Dockerfile.dockerignore:
#
#   docker build -f cluster/Dockerfile -t surfnav:0.1.0 .
#
# Every shard and the merge must run the same image: a shard's manifest records a hash of the executable,
# and `surfnav sweep merge` refuses shards of another build.

# Builder: the workspace as committed (generated/ included, so neither Python nor CasADi is needed), the
# dependencies exactly as in Cargo.lock. Both stages on Debian bookworm, so that the binary's glibc is the
# runtime's.
FROM rust:1-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked -p surfnav --bin surfnav

# Runtime: the binary alone (the figures' font is embedded; no system library beyond glibc is needed),
# with the repository's scenarios under /opt/surfnav/scenarios.
FROM debian:bookworm-slim
COPY --from=build /src/target/release/surfnav /usr/local/bin/surfnav
COPY scenarios /opt/surfnav/scenarios
# No ENTRYPOINT: a Kubernetes `command` and an AWS Batch `command` then both replace CMD alone.
WORKDIR /results
CMD ["surfnav", "--help"]
