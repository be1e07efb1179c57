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
	@echo '--- cyclo-service on http://127.0.0.1:8080 (web form at /, contract at /openapi.yaml); Ctrl-C stops it ---'
	$(BUILD_DIR)/bin/cyclo-service --data-dir ./data

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bin/cyclo-bench
	$(BUILD_DIR)/bin/cyclo-bench-hhc
	$(BUILD_DIR)/bin/cyclo-bench-cam
	$(BUILD_DIR)/bin/cyclo-bench-rig

clean:
	rm -rf $(BUILD_DIR)
