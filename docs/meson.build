# docs/: Markdown guides (method.md, identify.md). Nothing is generated yet.
install_data('method.md', 'identify.md', install_dir: get_option('datadir') / 'doc' / 'libgyrf')
