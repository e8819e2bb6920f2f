# docs/: Markdown guides, installed as they are. Nothing is generated yet.
install_data('method.md', 'identify.md', 'allan.md', 'estimators.md', 'bindings.md', install_dir: get_option('datadir') / 'doc' / 'libgyrf')
