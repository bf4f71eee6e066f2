# One image for the three xhmap services, built from Debian's packages.
# Build from the repository root:  docker-compose -f docker/compose.yaml build
FROM debian:bookworm
WORKDIR /opt/xhmap
COPY scripts/setup.sh scripts/setup.sh
RUN bash scripts/setup.sh
COPY . .
RUN rm -rf build && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DBUILD_TESTING=OFF -DXHMAP_BUILD_BENCHMARKS=OFF \
    && cmake --build build --target xhmap-camera xhmap-tilt xhmap-obstacles xhmap-grid-viewer
ENV FASTRTPS_DEFAULT_PROFILES_FILE=/opt/xhmap/qos_profiles/xhmap_profiles.xml \
    ROS_LOCALHOST_ONLY=1
