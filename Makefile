# Two commands do everything on a fresh Debian 12 machine:
#   make run    install what is missing, build Release, run the main job
#   make test   install what is missing, build Release, run every test
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: all deps build run test bench clean

all: build

deps:
	docker/install-deps.sh

build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	@echo '--- cyclo performance: default Bath rig, 600 RPM, 40 deg nominal pitch ---'
	echo '{"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}}' | $(BUILD_DIR)/bin/cyclo performance -

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bin/cyclo-bench

clean:
	rm -rf $(BUILD_DIR)
