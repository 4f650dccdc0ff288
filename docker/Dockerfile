# herd: one image for every role; the command picks it:
#   herd-world --scenario FILE --out DIR | herd-sheep --id N | herd-sheepdog | fast-discovery-server
# (herd-static-endpoints writes the static endpoint file of the star in each container)
# Build from the repository root:  docker build -f docker/Dockerfile -t herd .
# (docker/README.md: compose on one machine, one service per host across several.)

# --- build: the install script demo.sh uses (its run set), then the binaries only --------------
# Layers from the least to the most often changed, so that a rebuild reuses what it can: the
# packages (rebuilt only when install-deps.sh changes), then the sources and the compile, which
# keeps its ccache in a build cache mount so that a source change recompiles only what changed
# (without precompiled headers: ccache caches no compile that uses one).
FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/
RUN ./scripts/install-deps.sh --run \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends ccache \
 && rm -rf /var/lib/apt/lists/*
# The sources of the binaries only (never a local build/ tree: its CMake cache names another
# directory; nor tests/ or scenarios/, whose changes need no recompile).
COPY CMakeLists.txt ./
COPY cmake/ cmake/
COPY agents/ agents/
COPY bench/ bench/
COPY common/ common/
COPY config/ config/
COPY herd/ herd/
COPY idl/ idl/
COPY scripts/plot_run.py scripts/plot_sweep.py scripts/sweep_stats.py scripts/
COPY sheepdog/ sheepdog/
COPY world/ world/
ENV CCACHE_DIR=/ccache
RUN --mount=type=cache,target=/ccache \
    cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHERD_WITH_TESTS=OFF -DHERD_WITH_PYTHON=OFF \
          -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DHERD_PRECOMPILED_HEADERS=OFF >/dev/null \
 && cmake --build build -j"$(nproc)" --target herd herd-world herd-sheep herd-sheepdog herd-pingpong herd-static-endpoints \
 && (ccache --show-stats | grep -Ei 'hits|misses' || true)

# --- runtime: the shared libraries the binaries link, nothing else ----------------------------
FROM debian:bookworm
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libyaml-cpp0.7 libspdlog1.10 \
 && rm -rf /var/lib/apt/lists/*
# From the least to the most often changed. Fast DDS's discovery server (from fastdds-tools,
# built against the same libfastrtps2.9), so that the one image can also be the discovery-server
# service; its CLI wrapper (python) is left out.
COPY --from=build /usr/bin/fast-discovery-server /usr/local/bin/
COPY scenarios/ /herd/scenarios/
# The binaries find their profiles at <bin>/../share/herd/herd_profiles.xml.
COPY --from=build /src/build/share/herd/ /usr/local/share/herd/
COPY --from=build /src/build/bin/herd /src/build/bin/herd-world /src/build/bin/herd-sheep \
                  /src/build/bin/herd-sheepdog /src/build/bin/herd-pingpong \
                  /src/build/bin/herd-static-endpoints /usr/local/bin/
# Containers and hosts share no memory: UDP only (participant profile herd_participant, the default).
ENV HERD_TRANSPORT=udp
WORKDIR /herd
# No ENTRYPOINT: the command is the role.
CMD ["herd-world", "--help"]
