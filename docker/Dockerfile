# The image of the three xhmap services, built from the source tree and
# Debian's packages. Build from the repository root (scripts/compose.sh does):
#   docker-compose -f docker/compose.yaml build
#
# Stage 'build' installs the build dependencies (scripts/setup.sh
# --build-only) and builds only the service programs, without tests or
# benchmarks. The runtime stage
# installs only the packages holding the shared libraries those programs load.
# BASE_IMAGE is a Debian 12 image (scripts/compose.sh makes one locally with
# debootstrap).

ARG BASE_IMAGE=debian:bookworm
FROM ${BASE_IMAGE} AS build
WORKDIR /opt/xhmap
COPY scripts/setup.sh scripts/setup.sh
RUN bash scripts/setup.sh --build-only && rm -rf /var/lib/apt/lists/*
COPY CMakeLists.txt ./
COPY cmake cmake
COPY idl idl
COPY qos_profiles qos_profiles
COPY config config
COPY services services
COPY clients clients
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DBUILD_TESTING=OFF -DXHMAP_BUILD_BENCHMARKS=OFF \
    && cmake --build build --target xhmap-camera xhmap-tilt xhmap-obstacles xhmap-health
# The programs. XHMAP_CAMERA_MEDIA=1 adds any module the camera loads from its
# own folder for image files, video devices or disparity replay, with the
# libraries that brings in; the synthetic scene needs none.
ARG XHMAP_CAMERA_MEDIA=0
RUN mkdir -p /out/bin \
    && cp build/services/camera/xhmap-camera build/services/tilt/xhmap-tilt \
          build/services/obstacle/xhmap-obstacles build/services/common/health/xhmap-health \
          /out/bin/ \
    && if [ "$XHMAP_CAMERA_MEDIA" = 1 ]; then \
         find build/services/camera -maxdepth 1 -name '*.so' -exec cp {} /out/bin/ ';'; \
       fi
COPY docker/runtime_packages.sh docker/runtime_packages.sh
RUN bash docker/runtime_packages.sh /out/bin/* >/out/packages.txt

FROM ${BASE_IMAGE}
COPY --from=build /out/packages.txt /tmp/packages.txt
RUN apt-get update -qq \
    && xargs -a /tmp/packages.txt env DEBIAN_FRONTEND=noninteractive \
         apt-get install -y -qq --no-install-recommends \
    && rm -rf /var/lib/apt/lists/* /tmp/packages.txt
WORKDIR /opt/xhmap
COPY --from=build /out/bin bin
COPY config config
COPY qos_profiles qos_profiles
ENV FASTRTPS_DEFAULT_PROFILES_FILE=/opt/xhmap/qos_profiles/xhmap_profiles.xml \
    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST \
    XHMAP_HEALTH_FILE=/tmp/xhmap.health
# An unprivileged user of a fixed uid and gid. Fast DDS shared memory
# segments (in /dev/shm, shared with the host by 'ipc: host') can only be
# used by processes of the uid that made them, so the services run as the
# uid of the host user who talks to them: docker/compose.yaml sets it
# (XHMAP_UID, XHMAP_GID; any uid works, it need not be this user's). Nothing
# is written below /opt/xhmap; the health file goes to /tmp, which every uid
# may write.
ARG XHMAP_UID=1000
ARG XHMAP_GID=1000
RUN groupadd --gid "$XHMAP_GID" xhmap \
    && useradd --uid "$XHMAP_UID" --gid "$XHMAP_GID" --no-create-home \
         --home-dir /nonexistent --shell /usr/sbin/nologin xhmap
USER ${XHMAP_UID}:${XHMAP_GID}
# Healthy while the service's diagnostics (one status a second, also written
# to XHMAP_HEALTH_FILE) are at most 5 s old and below ERROR. The start period
# covers start-up and discovery: the obstacle service reports ERROR until the
# camera's first frames arrive.
HEALTHCHECK --interval=10s --timeout=5s --start-period=30s --retries=3 \
  CMD ["/opt/xhmap/bin/xhmap-health"]
