# herd: one image for every role; the command picks it:
#   herd-world --scenario FILE --out DIR | herd-sheep --id N | herd-sheepdog | fast-discovery-server
# Build from the repository root:  docker build -f docker/Dockerfile -t herd .
# (docker/README.md: compose on one machine, one service per host across several.)

# --- build: the same two scripts the README uses on a fresh Debian bookworm -------------------
FROM debian:bookworm AS build
WORKDIR /src
# The sources only (never a local build/ tree: its CMake cache names another directory).
COPY CMakeLists.txt ./
COPY agents/ agents/
COPY bench/ bench/
COPY common/ common/
COPY config/ config/
COPY herd/ herd/
COPY idl/ idl/
COPY scenarios/ scenarios/
COPY scripts/ scripts/
COPY sheepdog/ sheepdog/
COPY tests/ tests/
COPY world/ world/
RUN ./scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
RUN ./scripts/build.sh

# --- runtime: the shared libraries the binaries link, nothing else ----------------------------
FROM debian:bookworm
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libyaml-cpp0.7 libspdlog1.10 \
 && rm -rf /var/lib/apt/lists/*
# The binaries find their profiles at <bin>/../share/herd/herd_profiles.xml.
COPY --from=build /src/build/bin/herd /src/build/bin/herd-world /src/build/bin/herd-sheep \
                  /src/build/bin/herd-sheepdog /src/build/bin/herd-pingpong /usr/local/bin/
COPY --from=build /src/build/share/herd/ /usr/local/share/herd/
COPY --from=build /src/scenarios/ /herd/scenarios/
# Fast DDS's discovery server (from fastdds-tools, built against the same libfastrtps2.9), so the
# one image can also be the discovery-server service; its CLI wrapper (python) is left out.
COPY --from=build /usr/bin/fast-discovery-server /usr/local/bin/
# Containers and hosts share no memory: UDP only (participant profile herd_participant_udp).
ENV HERD_TRANSPORT=udp
WORKDIR /herd
# No ENTRYPOINT: the command is the role.
CMD ["herd-world", "--help"]
