# The embedded shaders (shaders/embed.py), generated here so that they land in
# build/src/render: the renderer's private folder, on no other target's path.
render_shaders = custom_target('render_shaders',
  input : shader_files, output : ['mg_shaders.c', 'mg_shaders.h'], depends : shader_checks,
  command : [find_program('python3'), shader_embed, '@OUTPUT0@', '@OUTPUT1@', '@INPUT@'])
