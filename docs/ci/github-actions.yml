# .github/workflows/tactile.yml: build every exhibit in 4 shards through the shared cache.
# The main branch writes to the cache; pull requests only read it (and cannot poison it).
# docs/cache.md explains every setting.
name: tactile exhibits

on:
  push:
    branches: [main]
  pull_request:

env:
  TACTILEMAKE_CACHE_URL: s3://museum-tactile-cache/v1
  # true on main, false on pull requests
  TACTILEMAKE_CACHE_WRITE: ${{ github.ref == 'refs/heads/main' && github.event_name == 'push' }}

jobs:
  build:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3, 4]
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
          cache: pip
      - run: python -m pip install "tactilemake[s3,zstd]"
      - name: build shard ${{ matrix.shard }}/4
        env:
          # Only the main branch has the secret that may write; pull requests get read-only keys.
          AWS_ACCESS_KEY_ID: ${{ github.event_name == 'push' && secrets.CACHE_WRITER_KEY_ID || secrets.CACHE_READER_KEY_ID }}
          AWS_SECRET_ACCESS_KEY: ${{ github.event_name == 'push' && secrets.CACHE_WRITER_SECRET || secrets.CACHE_READER_SECRET }}
        run: |
          tactilemake build specs/ --shard ${{ matrix.shard }}/4 --manifest shard-${{ matrix.shard }}.json --json > report-${{ matrix.shard }}.json
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: shard-${{ matrix.shard }}
          path: |
            out/
            !out/**/.build/
            shard-${{ matrix.shard }}.json
            report-${{ matrix.shard }}.json

  manifest:
    needs: build
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: python -m pip install tactilemake
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
          merge-multiple: true
      - run: tactilemake manifest merge shard-*.json -o manifest.json
      - uses: actions/upload-artifact@v4
        with:
          name: manifest
          path: manifest.json

  determinism:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: python -m pip install tactilemake
      - run: tactilemake verify-determinism --sample 3 specs/
