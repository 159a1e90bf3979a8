# The tractive command line in a small image, for Kubernetes (deploy/k8s/map-job.yaml) or
# any container scheduler. Build from the repository root (the context must be the whole
# workspace; .dockerignore keeps target/ and .git/ out of it):
#
#   docker build -f deploy/docker/Dockerfile -t tractive:latest .
#
# A cold build compiles the whole dependency tree (polars included): count on the better
# part of half an hour on 2 cores.
#
# The image holds:
#   /usr/local/bin/tractive     the binary (debug info stripped)
#   /opt/tractive/data          the repository's data/ (soils, tires, vehicles, scenarios,
#                               maps), e.g. /opt/tractive/data/maps/example.toml
# and works in /opt/tractive, so the default `--data` (`data` in the current directory) is
# /opt/tractive/data; pass `--data` for a mounted folder of your own.

FROM rust:1.95-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked --bin tractive \
    && strip --strip-debug target/release/tractive \
    && cp target/release/tractive /tractive

FROM debian:bookworm-slim
COPY --from=build /tractive /usr/local/bin/tractive
COPY data/ /opt/tractive/data/
WORKDIR /opt/tractive
# Runs as root, so that it can write to a shared volume whatever its ownership; set
# runAsUser/fsGroup in the pod (or `docker run --user`) where the volume allows it.
ENTRYPOINT ["tractive"]
CMD ["--help"]
