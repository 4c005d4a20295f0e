# Conveniences around the scripts the README names.
.PHONY: demo test build clean
demo:
	scripts/demo.sh
test:
	scripts/test.sh
build:
	scripts/build.sh build
clean:
	rm -rf build build-asan
