# The two commands of the README, and the pieces they are made of.
.PHONY: demo test setup web models media

demo:   ## set up, build, and run the bridge serving the app (simulated sensors, demo video)
	scripts/demo.sh

test:   ## set up and run the whole test suite
	scripts/test.sh

setup:
	scripts/setup.sh test

web:
	scripts/build-web.sh

models:
	scripts/models.sh

media:
	scripts/media.sh
