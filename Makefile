# Two entry points, both self-contained on a fresh Debian 12 machine (run as root):
#   make render  installs missing packages, builds build/lanes, renders the bundled scene
#   make test    same set-up, then runs every test
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
PACKAGES := cmake g++ make pkg-config libtbb-dev libhwy-dev libopenexr-dev \
            libtinyobjloader-dev libgtest-dev libbenchmark-dev libpugixml-dev libpng-dev \
            libembree-dev
DEFAULT_SCENE := scenes/default/default.xml

.PHONY: all deps configure build render test bench clean

all: build

deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing: $$missing"; \
	    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	  else \
	    echo "Missing packages (run as root or install them): $$missing" >&2; exit 1; \
	  fi; \
	fi

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

render: build
	./$(BUILD_DIR)/lanes render $(DEFAULT_SCENE)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD_DIR)/lanes_bench

clean:
	rm -rf $(BUILD_DIR)
