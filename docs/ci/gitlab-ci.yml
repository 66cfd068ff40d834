# .gitlab-ci.yml: build every exhibit in 4 parallel shards through the shared cache.
# The default branch writes to the cache; merge requests only read it. docs/cache.md explains it.
stages: [build, merge, check]

variables:
  TACTILEMAKE_CACHE_URL: s3://museum-tactile-cache/v1
  TACTILEMAKE_CACHE_WRITE: "false"
  PIP_CACHE_DIR: "$CI_PROJECT_DIR/.pip"

default:
  image: python:3.11
  cache:
    paths: [.pip]

build:
  stage: build
  parallel: 4
  rules:
    - if: $CI_COMMIT_BRANCH == $CI_DEFAULT_BRANCH
      variables:
        TACTILEMAKE_CACHE_WRITE: "true"   # protected variables hold the writing keys
    - if: $CI_PIPELINE_SOURCE == "merge_request_event"
  script:
    - python -m pip install "tactilemake[s3,zstd]"
    - tactilemake build specs/ --shard "$CI_NODE_INDEX/$CI_NODE_TOTAL" --manifest "shard-$CI_NODE_INDEX.json" --json > "report-$CI_NODE_INDEX.json"
  artifacts:
    when: always
    paths:
      - out/
      - shard-*.json
      - report-*.json
    exclude:
      - out/**/.build/**

manifest:
  stage: merge
  needs: [build]
  script:
    - python -m pip install tactilemake
    - tactilemake manifest merge shard-*.json -o manifest.json
  artifacts:
    paths: [manifest.json]

determinism:
  stage: check
  needs: []
  script:
    - python -m pip install tactilemake
    - tactilemake verify-determinism --sample 3 specs/
